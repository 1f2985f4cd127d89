#pragma once

// The commit the `ecaif` binary was built from, stamped at build time: every build runs
// cmake/EcaifGitStamp.cmake, which rewrites a generated header when HEAD or the tree's state
// changed, so a rebuild after a commit records the new one without a configure step.

namespace ecaif::bench {

// Returns the commit (`git rev-parse HEAD`) the binary was built from, or "unknown" outside a
// git checkout.
const char* BuildGitCommit();

// Returns true when the tree differed from that commit (tracked changes or untracked files) at
// build time, or when the state could not be read.
bool BuildGitDirty();

}  // namespace ecaif::bench
