// The run configuration's messages declared, not defined: for a header that names them only by
// reference, so that it does not pull proto/config.pb.h (the generated code of every section)
// into everything that includes it. Its .cpp includes proto/config.pb.h.
#pragma once

namespace qs {
class RunConfig;
class SeedConfig;
}  // namespace qs
