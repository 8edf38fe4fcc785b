// The one translation unit that compiles tinygltf's implementation, under the project's
// configuration (tinygltf_config.h).
#define TINYGLTF_IMPLEMENTATION
#include "io/tinygltf_config.h"
