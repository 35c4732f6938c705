// The key reference (docs/scene_keys.md) is generated from the schema: see keys_test below.
#include <gtest/gtest.h>
