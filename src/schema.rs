//! The JSON Schema of a message type, as the recordings declare it.

use schemars::generate::SchemaSettings;
use schemars::transform::RecursiveTransform;
use schemars::{JsonSchema, Schema};
use serde_json::Value;

/// Closes an object schema: the message structs have exactly the fields they list.
fn close_object(schema: &mut Schema) {
    if schema.get("properties").is_some() {
        schema.insert("additionalProperties".to_string(), Value::Bool(false));
    }
}

/// The JSON Schema (draft 2020-12) of message type `T`, derived from the type itself so it
/// cannot drift from what serde writes. It describes serialisation: every field is required
/// (the writer fills every field; an `Option` is written as `null`). Sub-schemas are inlined
/// rather than referenced, and every object is closed (`additionalProperties: false`), so a
/// message with a field the type lacks is invalid. Keys come out sorted (serde_json's map is
/// ordered), so the schema bytes are the same on every run.
pub fn schema_of<T: JsonSchema>() -> Value {
    SchemaSettings::draft2020_12()
        .for_serialize()
        .with(|s| s.inline_subschemas = true)
        .with_transform(RecursiveTransform(close_object as fn(&mut Schema)))
        .into_generator()
        .into_root_schema_for::<T>()
        .to_value()
}
