// Placeholder: the reader is being written (issue #3).
#include "core/io/openfast_lin.h"
