// Internal to the spec loader: the state shared by the readers of each spec section.
#pragma once

#include <map>
#include <set>
#include <string>

#include "core/scene.h"
#include "lightguide/spec_node.h"

namespace lg {

struct build_state {
  scene& scn;
  std::map<std::string, int> materials;  // spec name -> scene material index
  std::set<std::string> ids;             // geometry and detector ids, unique together
};

void read_materials(const spec_node& materials, build_state& st);
// A material reference: a name from "materials" or an inline material object.
int read_material_ref(const spec_node& owner, const std::string& key, build_state& st,
                      const std::string& inline_name);
void read_geometry_entry(const spec_node& entry, build_state& st);
void read_source_entry(const spec_node& entry, build_state& st);
void read_detector_entry(const spec_node& entry, build_state& st);
// Reads "id", checks it is a non-empty, unique name.
std::string read_unique_id(const spec_node& entry, build_state& st);

}  // namespace lg
