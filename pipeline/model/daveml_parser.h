// DAVE-ML 2.0 XML -> DaveMlDocument: reads variableDef, breakpointDef,
// griddedTableDef, ungriddedTableDef, function (independentVarRef/Pts,
// dependentVarRef/Pts, functionDefn with table defs or refs), fileHeader name
// and checkData staticShots. Checks what is local to one element (required
// attributes, numbers, enumerations); cross-references, sizes and cycles are
// checked by the compiler. Every error names file, line and element.
#pragma once

#include <string>
#include <string_view>

#include "model/daveml_document.h"

namespace aeroid {

DaveMlDocument ParseDaveMlDocument(std::string_view xml_text, const std::string& source_name);

}  // namespace aeroid
