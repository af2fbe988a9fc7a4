#pragma once
// The key tables of a specimen's "geometry" (one per type) and "labeling" objects (render/base/schema.h): the
// parsers of geometry.cpp and labeling.cpp take their key lists, choices and ranges from them.
#include <string>
#include <vector>

#include "render/base/schema.h"

namespace fluorosim {

// "geometry": the "type" key and its variants ("geometry.sphere", ...), then one table per type.
const std::vector<SchemaObject>& geometrySchemas();
// The table of one geometry type (nullptr for an unknown type).
const SchemaObject* geometryTypeSchema(const std::string& type);
// "labeling".
const SchemaObject& labelingSchema();

}  // namespace fluorosim
