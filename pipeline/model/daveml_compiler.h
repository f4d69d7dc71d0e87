// DaveMlDocument -> DaveMlModel: checks the cross-references (every varID,
// bpID and gtID named exists, table sizes match their breakpoints, no variable
// is defined twice, no dependency cycle), orders the variables topologically,
// lowers calculations and functions into a DaveMlPlan (daveml_plan_builder.h)
// and sets up the SI boundary of inputs and outputs.
#pragma once

#include "model/daveml_document.h"
#include "model/daveml_model.h"

namespace aeroid {

DaveMlModel CompileDaveMl(const DaveMlDocument& doc);

}  // namespace aeroid
