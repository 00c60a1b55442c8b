/* commands.h - the occusim subcommands. Each returns the process exit status:
 * 0 success, 1 the run failed, 2 bad input or usage. */
#ifndef OCC_CLI_COMMANDS_H
#define OCC_CLI_COMMANDS_H

int occ_cmd_run(int argc, char **argv);
int occ_cmd_check(int argc, char **argv);
int occ_cmd_info(int argc, char **argv);
int occ_cmd_rate(int argc, char **argv);
int occ_cmd_validate(int argc, char **argv);
int occ_cmd_plot(int argc, char **argv);
int occ_cmd_tf(int argc, char **argv);
int occ_cmd_comfort(int argc, char **argv);
int occ_cmd_batch(int argc, char **argv);
int occ_cmd_fit(int argc, char **argv);
int occ_cmd_falling_head(int argc, char **argv);

/* The options of the spec commands (fit, tf SPEC): SPEC [-o DIR] [-j N] [--mpi]. jobs 0: not
 * given. Returns 0, or 2 after printing "occusim CMD: ..." and the usage to stderr. */
typedef struct occ_spec_args {
    const char *spec, *out;
    int jobs, mpi;
} occ_spec_args;
int occ_spec_args_parse(int argc, char **argv, const char *cmd, const char *usage, occ_spec_args *a);

/* 1 after printing usage to stdout when an argument is --help or -h, else 0. */
int occ_cli_help(int argc, char **argv, const char *usage);

#endif
