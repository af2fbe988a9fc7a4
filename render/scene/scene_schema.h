#pragma once
// The scene file's schema (issue 23): the key tables of every object a scene holds (render/base/schema.h: the
// top level, image, focus, the PSF kinds, specimens, geometry per type, labeling, camera, limits), the keys an
// object takes as it stands (its geometry type or PSF model), and the JSON Schema (draft 2020-12) made from the
// same tables: `fluorosim-cli schema`, committed as docs/scene.schema.json. The parsers read their key lists,
// choices and ranges from these tables, so the schema cannot list a key the parser refuses or miss one it takes.
#include <string>
#include <vector>

#include "render/base/schema.h"

namespace fluorosim {

// Every table, the top level ("scene") first, then image, focus, psf.generated, psf.measured, psf.submodel,
// specimen, geometry and its types, labeling, camera, limits.
const std::vector<SchemaObject>& sceneSchemaObjects();
// The table of an id of sceneSchemaObjects() (a programmer error, std::logic_error, for another id).
const SchemaObject& sceneSchemaObject(const std::string& id);

// The keys obj takes as it stands: "geometry": the table of its type (the first type when it has none);
// "psf": psf.measured when it has a "file", else psf.generated for its model; "psf.generated" and
// "psf.submodel": the keys of its model (its default model when it has none); "camera": its model's preset values
// as the defaults; any other id: its table.
SchemaObject schemaView(const std::string& id, const Json& obj);

// The JSON Schema of a scene file as text (2-space indent, a final newline): what `fluorosim-cli schema` prints.
std::string sceneJsonSchemaText();

}  // namespace fluorosim
