/* main.c - the occusim command: dispatch, --help, --version. */
#include <stdio.h>
#include <string.h>

#include "cli/commands.h"
#include "occusim/occusim.h"

static const char usage[] =
    "usage: occusim COMMAND [ARGS]\n"
    "\n"
    "Simulates a seated human occupant (URDF model, ODE dynamics) in an experiment.\n"
    "\n"
    "commands:\n"
    "  run SCENARIO [-o DIR]   run a scenario; writes DIR/channels.csv\n"
    "                          (default DIR: runs/<scenario name>)\n"
    "  check FILE              validate a model (.urdf) or a scenario (.yaml) without running\n"
    "  info MODEL              bodies, joints, degrees of freedom, masses, total mass\n"
    "  rate REF.csv SIM.csv [--metric iso18571|cora|sprague-geers|russell] [--json]\n"
    "       [--ref-column NAME] [--sim-column NAME]\n"
    "                          rate a simulated curve against a reference curve\n"
    "  validate SUITE [-o DIR] [-j N] [--set NAME=VALUE]... [--strict]\n"
    "                          run a validation suite; writes DIR/report.html, report.md,\n"
    "                          summary.csv, summary.json (default DIR: reports/<suite name>)\n"
    "  plot RUN_DIR CHANNEL... [-o FILE.png|FILE.svg]\n"
    "                          draw channels of a run against time\n"
    "  tf RUN_DIR --in CHANNEL --out CHANNEL [--lines FILE | --scenario FILE --input BODY.C |\n"
    "     --welch segment=...] [-o FILE.csv]\n"
    "                          transfer function (frequency, gain, phase, coherence)\n"
    "  tf SPEC.yaml [-o DIR] [-j N] [--mpi]\n"
    "                          6-DOF frequency response of a scenario; writes DIR/tf.csv,\n"
    "                          DIR/tf_gain.svg (default DIR: runs/<spec name>)\n"
    "  comfort RUN_DIR [--channel NAME]... [--json]\n"
    "                          ISO 2631-1 comfort, motion sickness dose and SVC sickness\n"
    "  falling-head RUN_DIR --posture supine|prone|sitting [--release S] [--window S] [--json] ...\n"
    "                          falling-heads metrics: peak accelerations, fall, rotation,\n"
    "                          first stop, effective neck stiffness S\n"
    "  batch SPEC [-o DIR] [-j N] [--mpi] [--rerun]\n"
    "                          run a batch of scenario variants; writes DIR/summary.csv,\n"
    "                          DIR/batch.h5, DIR/cases/ID/ (default DIR: runs/<spec name>)\n"
    "  fit SPEC [-o DIR] [-j N] [--mpi]\n"
    "                          identify parameters with NLopt over validation cases; writes\n"
    "                          DIR/evaluations.csv, DIR/best_overlay.yaml (default DIR: fits/<spec name>)\n"
    "  --help                  this text\n"
    "  --version               the version\n"
    "\n"
    "exit status: 0 success, 1 the run failed, 2 bad input.\n"
    "File formats: docs/formats.md.\n";

int main(int argc, char **argv)
{
    if (argc < 2) {
        fputs(usage, stderr);
        return 2;
    }
    const char *cmd = argv[1];
    if (strcmp(cmd, "--help") == 0 || strcmp(cmd, "-h") == 0 || strcmp(cmd, "help") == 0) {
        fputs(usage, stdout);
        return 0;
    }
    if (strcmp(cmd, "--version") == 0) {
        printf("occusim %s\n", occ_version());
        return 0;
    }
    if (strcmp(cmd, "run") == 0) return occ_cmd_run(argc - 2, argv + 2);
    if (strcmp(cmd, "check") == 0) return occ_cmd_check(argc - 2, argv + 2);
    if (strcmp(cmd, "info") == 0) return occ_cmd_info(argc - 2, argv + 2);
    if (strcmp(cmd, "rate") == 0) return occ_cmd_rate(argc - 2, argv + 2);
    if (strcmp(cmd, "validate") == 0) return occ_cmd_validate(argc - 2, argv + 2);
    if (strcmp(cmd, "plot") == 0) return occ_cmd_plot(argc - 2, argv + 2);
    if (strcmp(cmd, "tf") == 0) return occ_cmd_tf(argc - 2, argv + 2);
    if (strcmp(cmd, "comfort") == 0) return occ_cmd_comfort(argc - 2, argv + 2);
    if (strcmp(cmd, "batch") == 0) return occ_cmd_batch(argc - 2, argv + 2);
    if (strcmp(cmd, "fit") == 0) return occ_cmd_fit(argc - 2, argv + 2);
    if (strcmp(cmd, "falling-head") == 0) return occ_cmd_falling_head(argc - 2, argv + 2);
    fprintf(stderr, "occusim: unknown command '%s'\n%s", cmd, usage);
    return 2;
}
