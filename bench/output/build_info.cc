#include "bench/output/build_info.h"

#include "ecaif_git_stamp.h"

namespace ecaif::bench {

const char* BuildGitCommit() { return ECAIF_GIT_COMMIT; }

bool BuildGitDirty() { return ECAIF_GIT_DIRTY != 0; }

}  // namespace ecaif::bench
