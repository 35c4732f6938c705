// The key reference of scene and sweep files, generated from the schema: an archive of the
// settings protocol (core/settings.hpp) that, walking the Visit functions over default specs,
// lists each key with its type, default, admissible range, unit and rules. `zerog keys` prints
// it; docs/scene_keys.md is its Markdown form (a test keeps the two the same).
#pragma once

#include <string>
#include <vector>

namespace zerog {

struct KeyRow {
  std::string key;    // dotted path; an entry of a list is `list[]` (`script[].t_s`)
  std::string type;   // number, integer, bool, string, enum (a, b), array of 3 numbers, …
  std::string value;  // the default: what a key left out of the file is
  std::string range;  // Check::Describe() for numbers, "—" where there is none
  std::string unit;   // from the name's suffix (`_m_s` → m/s), "—" where there is none
  std::string rules;  // the schema's cross-field rules at this key (Require), "; "-separated
};

std::vector<KeyRow> SceneKeys();
std::vector<KeyRow> SweepKeys();

// The unit a key's name ends in: "speed_m_s" → "m/s", "inertia_kg_m2" → "kg·m²",
// "settle_band" → "—".
std::string UnitOfKey(const std::string& name);

// The largest magnitude a number of this key may have, by the unit its name ends in: past what
// any lab rig or capture experiment reaches by orders of magnitude, and small enough that no
// product of two such values overflows or loses the contact queries' precision (a finger 1e308 m
// thick sent FCL's GJK into an assertion). Applies where the key's own check leaves a side open.
double PhysicalMagnitude(const std::string& name);

// Aligned columns (`zerog keys`) and the Markdown of docs/scene_keys.md (`--markdown`).
std::string KeysText();
std::string KeysMarkdown();

}  // namespace zerog
