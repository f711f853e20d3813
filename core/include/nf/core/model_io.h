// Forwarding header: the file formats live in nf/core/io/.
#include "nf/core/io/model_io.h"  // IWYU pragma: export
