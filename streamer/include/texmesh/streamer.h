// The streaming client (issue: the streamer). Placeholder for the scheduler and transports.
#pragma once

namespace texmesh {
// Version of the streaming protocol this library implements.
int streamer_protocol_version();
}  // namespace texmesh
