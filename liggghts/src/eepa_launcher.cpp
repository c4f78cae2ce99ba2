/*
 * eepa_launcher.cpp — the body of `liggghts-eepa`: Debian's LIGGGHTS, run with the eepa
 * plugin loaded.
 *
 * It behaves like the `liggghts` binary (the LAMMPS constructor parses -in, -var, -log,
 * -echo, -screen, ...), serially or under mpirun, after loading the plugin: the plugin's
 * static initialisers add the eepa styles to LIGGGHTS' factories, before any deck is read.
 */
#include <mpi.h>

#include <dlfcn.h>
#include <signal.h>
#include <stdio.h>
#include <string.h>

#include "input.h"
#include "lammps.h"
#include "signal_handling.h"

extern "C" int eepa_liggghts_launch(int argc, char **argv, const char *plugin_path)
{
    // Load the plugin first, so that a missing or broken one is reported plainly.
    void *plugin = dlopen(plugin_path, RTLD_NOW | RTLD_LOCAL);
    if (!plugin) {
        fprintf(stderr, "liggghts-eepa: cannot load the eepa LIGGGHTS plugin %s: %s\n"
                        "  (build it with: cargo build --release -p eepa-liggghts)\n",
                plugin_path, dlerror());
        return 1;
    }

    // The same signal behaviour as Debian's binary: SIGINT/SIGTERM ask LIGGGHTS to stop at
    // the next step, SIGUSR1 to write a restart file.
    struct sigaction quit_action, restart_action;
    memset(&quit_action, 0, sizeof(quit_action));
    memset(&restart_action, 0, sizeof(restart_action));
    quit_action.sa_handler = LAMMPS_NS::SignalHandler::int_handler;
    restart_action.sa_handler = LAMMPS_NS::SignalHandler::usr1_handler;
    sigaction(SIGINT, &quit_action, NULL);
    sigaction(SIGTERM, &quit_action, NULL);
    sigaction(SIGUSR1, &restart_action, NULL);

    MPI_Init(&argc, &argv);
    LAMMPS_NS::LAMMPS *lammps = new LAMMPS_NS::LAMMPS(argc, argv, MPI_COMM_WORLD);
    // What the plugin adds to a LAMMPS instance before the deck (the fix style of the implicit
    // rolling friction, eepa_rolling_pass.h).
    typedef void (*Attach)(void *);
    Attach attach = reinterpret_cast<Attach>(dlsym(plugin, "eepa_liggghts_attach"));
    if (attach) attach(lammps);
    lammps->input->file();
    delete lammps;
    MPI_Finalize();
    return 0;
}
