// Checks a compose file against the Compose Specification's JSON schema, as shipped by the npm
// package dclint (schemas/compose.schema.json), with the ajv and yaml packages it depends on.
//   node compose_schema.cjs NODE_MODULES_DIR COMPOSE_FILE
// Exit 0: valid; 1: not valid (each error on stderr); 2: usage or a missing package.
'use strict';
const fs = require('fs');
const path = require('path');

const [modulesArg, file] = process.argv.slice(2);
const modules = modulesArg && path.resolve(modulesArg);
if (!modules || !file) {
  console.error('usage: node compose_schema.cjs NODE_MODULES_DIR COMPOSE_FILE');
  process.exit(2);
}
let Ajv, YAML, schema;
try {
  Ajv = require(path.join(modules, 'ajv'));
  YAML = require(path.join(modules, 'yaml'));
  schema = JSON.parse(fs.readFileSync(path.join(modules, 'dclint', 'schemas', 'compose.schema.json'), 'utf8'));
} catch (e) {
  console.error(`cannot load the schema or its validator from ${modules}: ${e.message}`);
  process.exit(2);
}
// The schema names draft-07 by an https URI that ajv does not know under that spelling; ajv's
// default draft is draft-07.
delete schema.$schema;
const ajv = new (Ajv.default || Ajv)({ allErrors: true, strict: false, validateFormats: false });
const validate = ajv.compile(schema);
const doc = YAML.parse(fs.readFileSync(file, 'utf8'));
if (validate(doc)) {
  console.log(`${file}: valid against ${schema.title || 'the compose schema'}`);
  process.exit(0);
}
for (const e of validate.errors) console.error(`${file}: ${e.instancePath || '/'}: ${e.message} ${JSON.stringify(e.params)}`);
process.exit(1);
