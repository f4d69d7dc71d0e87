// Checks an HDF5 artifact against the machine-readable form of its schema
// (schemas/<name>.schema.toml): every required object present with the right
// kind, type, rank and unit, every required attribute present with the right
// type, and nothing present that the schema does not document. Generic: each
// artifact kind only adds its own schema file.
//
//   auto problems = CheckArtifactAgainstSchema("out/m001.h5", "schemas/maneuver.schema.toml");
//   for (const auto& p : problems) std::cerr << p << "\n";   // empty = conforms
//
// Schema file format (see schemas/README.md for the full description):
//   schema = "aeroid.maneuver"          # root attribute `schema` must equal this
//   schema_version = 1                  # root attribute `schema_version` must equal this
//   include = ["artifact.schema.toml"]  # entries shared by every artifact (relative path)
//   [[group]]     path = "/sensors"
//   [[dataset]]   path = "/channels/*"  type = "double"  rank = 1  unit = "channel"  required =
//   false
//   [[attribute]] object = "/info"  name = "mach"  type = "double"  required = false
// A "*" path segment matches any one name. `required` defaults to true; for a
// path like "/sensors/*/position_body" it means: inside every group that
// matches "/sensors/*". Dataset `type` is double | int | string; `rank` 0, 1 or
// 2 (absent: any); `unit` an SI unit string, "*" (any SI unit) or "channel"
// (the unit of the canonical channel named by the last path segment,
// core/channels.h). Attribute `type` is string | double | int | double_array;
// name "*" documents any attribute of that object. The `unit` attribute of a
// dataset is checked through the dataset's `unit`, not listed.
#pragma once

#include <string>
#include <vector>

namespace aeroid {

// One line per problem, each naming file and object path; empty if the file
// conforms. Throws InputError if the schema file itself is absent or malformed.
std::vector<std::string> CheckArtifactAgainstSchema(const std::string& h5_path,
                                                    const std::string& schema_toml_path);

}  // namespace aeroid
