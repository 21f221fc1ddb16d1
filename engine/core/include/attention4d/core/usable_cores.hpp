// How many cores this process may use: A4D_THREADS when set (a workflow's job says how many it
// was given: the study's Snakefile passes a job's threads), else the CPUs of the process's
// affinity mask (what a Slurm job or `taskset` allows), else every core online. Every pool of
// threads the library starts is sized by it, so that jobs side by side on one node do not each
// start a thread per core of the node.
#pragma once

namespace a4d {

// At least 1. Read once (the environment and the mask are a run's).
unsigned usable_cores();

}  // namespace a4d
