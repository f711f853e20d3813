// Forwarding header: the file formats live in nf/core/io/.
#include "nf/core/io/fll_format.h"  // IWYU pragma: export
