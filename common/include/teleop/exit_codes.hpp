#pragma once
// The exit status of every program of the project (teleop_sim, master_node, slave_node,
// channel_shaper, fake_arm_driver, merge_summaries, the bench programs, the Python tools).
// README.md "Exit codes" documents the same table.

namespace teleop {

constexpr int kExitOk = 0;       ///< done (also after SIGINT/SIGTERM), or --help
constexpr int kExitUsage = 1;    ///< bad command line or bad config: nothing ran
constexpr int kExitRuntime = 2;  ///< I/O or runtime error (cannot write the output, bad input file, ...)
constexpr int kExitFault = 3;    ///< the run diverged or stopped safely after a fault
constexpr int kExitPeer = 4;     ///< a peer or the DDS layer failed (no match, DDS error, arm driver gone)

}  // namespace teleop
