#pragma once
// The one configuration under which fdtess compiles and uses tinygltf; every file that
// includes tiny_gltf.h includes it through this header (tinygltf_impl.cpp also defines
// TINYGLTF_IMPLEMENTATION first).
//
// tinygltf is compiled under its own namespace name: libdraco.so exports the tinygltf::
// symbols of the copy it bundles (another version, other class layouts), and two definitions
// of one symbol would let the dynamic linker mix them.
#define tinygltf fdtess_tinygltf
#define TINYGLTF_NO_STB_IMAGE        // images are never decoded
#define TINYGLTF_NO_STB_IMAGE_WRITE  // fdtess does not write through tinygltf
#define TINYGLTF_NO_EXTERNAL_IMAGE   // nor reads image files
#include <tiny_gltf.h>
