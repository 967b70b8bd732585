#include "texmesh/streamer.h"

namespace texmesh {
int streamer_protocol_version() { return 1; }
}  // namespace texmesh
