/* setup_memo.h - per-process memo of the controllers' set-up problems (synergies and balance
 * activation), keyed by a 64-bit FNV-1a hash of the model (its address, file and sizes), the
 * chain, the gravity, every body's pose and every muscle's length, activation, fibre length and
 * force. The last four results of each kind are kept; a hit is a deep copy of what the
 * computation returned. Not thread-safe (nothing in occusim is: ODE is not). */
#ifndef OCC_CONTROL_SETUP_MEMO_H
#define OCC_CONTROL_SETUP_MEMO_H

#include <stdint.h>

#include "occusim/control.h"

/* what: 0 synergies, 1 balance activation. */
uint64_t ctrl_memo_key(const occ_model *m, const occ_data *d, const occ_chain_def *chain, int what);

/* 1 and a deep copy into *out (free with occ_synergy_info_free) when the key is held, else 0. */
int ctrl_memo_synergy_get(uint64_t key, occ_synergy_info *out);
void ctrl_memo_synergy_put(uint64_t key, const occ_synergy_info *s);

/* 1 and the n activations, residual and report (either may be NULL) when held, else 0. */
int ctrl_memo_balance_get(uint64_t key, int n, double *a, double *residual, occ_qp_report *report);
void ctrl_memo_balance_put(uint64_t key, int n, const double *a, double residual, const occ_qp_report *report);

#endif
