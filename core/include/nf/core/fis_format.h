// Forwarding header: the file formats live in nf/core/io/.
#include "nf/core/io/fis_format.h"  // IWYU pragma: export
