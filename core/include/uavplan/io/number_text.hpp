#pragma once
// Numbers in messages as the user wrote them: the shortest text that reads
// back as the same double, so that 50000.9 is not "50000", 180.0000001 not
// "180.000000" and 1e308 not 309 digits.
#include <string>

namespace uavplan::io {

/// The shortest %g text (1 to 17 significant digits) that parses back to
/// `v`; "nan", "inf" and "-inf" for the non-finite.
[[nodiscard]] std::string number_text(double v);

/// A length in metres that uavplan computed (a height from the terrain and
/// agl_m), not one the user wrote: number_text of it to the millimetre, so
/// that a message says 41.959, not 41.959092088488 ("0", never "-0").
[[nodiscard]] std::string metres_text(double metres);

}  // namespace uavplan::io
