//! The OpenAPI 3.0.3 rendering of the document (`GET /openapi-3.0.json`,
//! `openapi --v3-0`, the committed `openapi/openapi-3.0.json`), for client
//! generators that read 3.0 only (progenitor, `tests/clients/rust/`).
//!
//! It is made from the 3.1 document the service serves (`/openapi.json`),
//! never written by hand, so the two cannot drift apart. The conversion is
//! hand-written here: no maintained crate down-converts 3.1 to 3.0 (the one
//! on crates.io, `openapi31to30`, has a single 0.0.1 release). It covers the
//! 3.1 constructs that this document uses, and the few others of the same
//! kinds; each rule below says what 3.1 construct becomes what 3.0 one, and
//! why.
//!
//! Document:
//! - `openapi: "3.1.0"` → `"3.0.3"`.
//! - `jsonSchemaDialect`, `webhooks`, `components.pathItems`, `info.summary`
//!   and `info.license.identifier` are dropped: 3.0 has none of them (its
//!   license has a `name` and a `url` only).
//!
//! Schemas (every schema of `components.schemas`, of a parameter, a header
//! or a media type, and every schema inside those):
//! - a numeric `exclusiveMinimum: x` (3.1, JSON Schema 2020-12) →
//!   `minimum: x` + `exclusiveMinimum: true` (3.0's boolean modifier of
//!   `minimum`); likewise `exclusiveMaximum` → `maximum` + boolean. Where an
//!   inclusive bound is also given, the stricter of the two is kept.
//! - `type: [T, "null"]` → `type: T` + `nullable: true` (3.0 has one type per
//!   schema and says "or null" with `nullable`); several non-null types →
//!   `anyOf` of one schema per type.
//! - `oneOf`/`anyOf` with `{type: "null"}` alternatives → the other
//!   alternatives + `nullable: true`: one `$ref` alternative becomes
//!   `allOf: [{$ref}]` + `nullable: true` (3.0 ignores the siblings of a
//!   `$ref`, so `nullable` cannot stand beside it; the `$ref`'s own siblings,
//!   its `description`, move to the outer schema), one inline alternative is
//!   merged into the outer schema, several stay a `oneOf`/`anyOf`.
//! - `const: v` → `enum: [v]` (3.0 has no `const`).
//! - `examples: [e, …]` (a JSON Schema array) → `example: e` (3.0 has one
//!   `example` per schema; the examples maps of media types are 3.0 too and
//!   are kept).
//! - JSON Schema keywords 3.0 does not have are dropped: `$schema`, `$id`,
//!   `$anchor`, `$comment`, `$defs`, `contentMediaType`, `contentEncoding`,
//!   `contentSchema`, `propertyNames`, `unevaluatedProperties`,
//!   `unevaluatedItems`, `dependentRequired`, `dependentSchemas`,
//!   `prefixItems`, `if`/`then`/`else`. What they assert (the keys of
//!   `ErrorDetail.details` are strings, say) is then unstated in the 3.0
//!   rendering; the service checks its inputs all the same.
//!
//! Operations:
//! - a request body of several media types (`POST /envelopes`: JSON and
//!   Arrow IPC `application/vnd.apache.arrow.stream`) → the JSON one alone,
//!   and the operation's description says which were left out: a generated
//!   client (progenitor) takes one request media type per operation. The
//!   3.1 document lists them all.
//! - a `default` response → the error ranges `4XX` and `5XX`, each with the
//!   `default`'s description and body (where the operation has no range of
//!   its own). progenitor counts `default` both as a success and as an error
//!   answer and allows one body type for each: a `default` of the JSON error
//!   body beside a 200 of another schema stops its generator. The `default`
//!   of this document is "any other error" (404, 405, 413, 500, 503 …),
//!   which is what `4XX` + `5XX` say in 3.0; so every error answer, listed
//!   or not, comes back from a generated client as the typed `ErrorBody`.

use serde_json::{Map, Value};

/// The media type kept where an operation's request body has several.
const JSON: &str = "application/json";

/// The JSON Schema keywords that 3.0's schema object does not have.
const DROPPED_SCHEMA_KEYWORDS: &[&str] = &[
    "$schema",
    "$id",
    "$anchor",
    "$comment",
    "$defs",
    "contentMediaType",
    "contentEncoding",
    "contentSchema",
    "propertyNames",
    "unevaluatedProperties",
    "unevaluatedItems",
    "dependentRequired",
    "dependentSchemas",
    "prefixItems",
    "if",
    "then",
    "else",
];

/// The HTTP methods of a path item (its other keys are not operations).
const METHODS: &[&str] = &[
    "get", "put", "post", "delete", "options", "head", "patch", "trace",
];

/// The 3.0.3 rendering of a 3.1 document (the rules of this module).
pub fn render(document: &Value) -> Value {
    let mut document = document.clone();
    let Some(root) = document.as_object_mut() else {
        return document;
    };
    root.insert("openapi".into(), Value::from("3.0.3"));
    root.remove("jsonSchemaDialect");
    root.remove("webhooks");
    if let Some(info) = root.get_mut("info").and_then(Value::as_object_mut) {
        info.remove("summary");
        if let Some(license) = info.get_mut("license").and_then(Value::as_object_mut) {
            license.remove("identifier");
        }
    }
    if let Some(components) = root.get_mut("components").and_then(Value::as_object_mut) {
        components.remove("pathItems");
        if let Some(schemas) = components.get_mut("schemas").and_then(Value::as_object_mut) {
            schemas.values_mut().for_each(schema);
        }
        for kind in ["parameters", "headers"] {
            if let Some(items) = components.get_mut(kind).and_then(Value::as_object_mut) {
                items.values_mut().for_each(parameter_or_header);
            }
        }
        if let Some(bodies) = components
            .get_mut("requestBodies")
            .and_then(Value::as_object_mut)
        {
            bodies.values_mut().for_each(content_of);
        }
        if let Some(responses) = components
            .get_mut("responses")
            .and_then(Value::as_object_mut)
        {
            responses.values_mut().for_each(response);
        }
    }
    if let Some(paths) = root.get_mut("paths").and_then(Value::as_object_mut) {
        for item in paths.values_mut().filter_map(Value::as_object_mut) {
            if let Some(parameters) = item.get_mut("parameters").and_then(Value::as_array_mut) {
                parameters.iter_mut().for_each(parameter_or_header);
            }
            for method in METHODS {
                if let Some(op) = item.get_mut(*method).and_then(Value::as_object_mut) {
                    operation(op);
                }
            }
        }
    }
    document
}

/// The rendering as pretty JSON (the committed `openapi/openapi-3.0.json`).
pub fn openapi_3_0_json() -> String {
    json_of(&super::openapi())
}

/// The rendering of `api` as pretty JSON.
fn json_of(api: &utoipa::openapi::OpenApi) -> String {
    let document = serde_json::to_value(api).unwrap_or(Value::Null);
    serde_json::to_string_pretty(&render(&document))
        .unwrap_or_else(|e| format!("{{\"error\": \"{e}\"}}"))
}

/// `GET /openapi-3.0.json`: the rendering of `api`, made once. Like
/// `/openapi.json` it is not an operation of the document, and gets the
/// caching headers of every GET (`ETag`, `Cache-Control: public`).
pub(crate) fn route<S: Clone + Send + Sync + 'static>(
    api: &utoipa::openapi::OpenApi,
) -> axum::routing::MethodRouter<S> {
    super::served(json_of(api))
}

/// An operation: its parameters, one request media type, its responses.
fn operation(op: &mut Map<String, Value>) {
    if let Some(parameters) = op.get_mut("parameters").and_then(Value::as_array_mut) {
        parameters.iter_mut().for_each(parameter_or_header);
    }
    let left_out = op
        .get_mut("requestBody")
        .map(json_request_only)
        .unwrap_or_default();
    if !left_out.is_empty() {
        let note = format!(
            "This OpenAPI 3.0 rendering lists only the JSON request body; the service also takes {} (see the OpenAPI 3.1 document, `/openapi.json`).",
            left_out
                .iter()
                .map(|m| format!("`{m}`"))
                .collect::<Vec<_>>()
                .join(", ")
        );
        append_description(op, &note);
    }
    if let Some(responses) = op.get_mut("responses").and_then(Value::as_object_mut) {
        responses.values_mut().for_each(response);
        default_as_error_ranges(responses);
    }
}

/// Keep only the JSON media type of a request body that has several;
/// the media types left out.
fn json_request_only(body: &mut Value) -> Vec<String> {
    content_of(body);
    let Some(content) = body.get_mut("content").and_then(Value::as_object_mut) else {
        return Vec::new();
    };
    if content.len() < 2 || !content.contains_key(JSON) {
        return Vec::new();
    }
    let left_out: Vec<String> = content.keys().filter(|k| *k != JSON).cloned().collect();
    content.retain(|k, _| k == JSON);
    left_out
}

/// A `default` response → `4XX` and `5XX` of the same description and
/// body (the ranges the operation already has are kept as they are).
fn default_as_error_ranges(responses: &mut Map<String, Value>) {
    let Some(default) = responses.remove("default") else {
        return;
    };
    for range in ["4XX", "5XX"] {
        responses
            .entry(range.to_string())
            .or_insert_with(|| default.clone());
    }
}

fn append_description(object: &mut Map<String, Value>, note: &str) {
    let text = match object.get("description").and_then(Value::as_str) {
        Some(d) if !d.trim().is_empty() => format!("{d}\n\n{note}"),
        _ => note.to_string(),
    };
    object.insert("description".into(), Value::from(text));
}

/// A response: its headers and its media types.
fn response(value: &mut Value) {
    if let Some(headers) = value.get_mut("headers").and_then(Value::as_object_mut) {
        headers.values_mut().for_each(parameter_or_header);
    }
    content_of(value);
}

/// A parameter or a header: its schema, or its media types.
fn parameter_or_header(value: &mut Value) {
    if let Some(s) = value.get_mut("schema") {
        schema(s);
    }
    content_of(value);
}

/// The schema of every media type of a request body, response or parameter.
fn content_of(value: &mut Value) {
    if let Some(content) = value.get_mut("content").and_then(Value::as_object_mut) {
        for media in content.values_mut() {
            if let Some(s) = media.get_mut("schema") {
                schema(s);
            }
        }
    }
}

/// A schema and every schema in it, by the rules of this module.
fn schema(value: &mut Value) {
    let Some(s) = value.as_object_mut() else {
        return;
    };
    // Inside first: the rules below then see converted alternatives.
    for key in ["items", "not", "additionalProperties"] {
        if let Some(inner) = s.get_mut(key) {
            schema(inner);
        }
    }
    if let Some(properties) = s.get_mut("properties").and_then(Value::as_object_mut) {
        properties.values_mut().for_each(schema);
    }
    if let Some(patterns) = s
        .get_mut("patternProperties")
        .and_then(Value::as_object_mut)
    {
        patterns.values_mut().for_each(schema);
    }
    for key in ["allOf", "oneOf", "anyOf"] {
        if let Some(list) = s.get_mut(key).and_then(Value::as_array_mut) {
            list.iter_mut().for_each(schema);
        }
    }
    for key in DROPPED_SCHEMA_KEYWORDS {
        s.remove(*key);
    }
    exclusive_bound(s, "exclusiveMinimum", "minimum", |exclusive, inclusive| {
        exclusive >= inclusive
    });
    exclusive_bound(s, "exclusiveMaximum", "maximum", |exclusive, inclusive| {
        exclusive <= inclusive
    });
    if let Some(value) = s.remove("const") {
        s.insert("enum".into(), Value::Array(vec![value]));
    }
    if let Some(examples) = s.remove("examples") {
        if let (false, Some(first)) = (
            s.contains_key("example"),
            examples.as_array().and_then(|a| a.first()),
        ) {
            s.insert("example".into(), first.clone());
        }
    }
    type_list(s);
    null_alternatives(s, "oneOf");
    null_alternatives(s, "anyOf");
}

/// A numeric `exclusiveMinimum` (or `exclusiveMaximum`) → the inclusive
/// keyword and the boolean; `stricter(exclusive, inclusive)` says whether
/// the exclusive bound is at least as strict as an inclusive one beside it.
fn exclusive_bound(
    s: &mut Map<String, Value>,
    exclusive_key: &str,
    inclusive_key: &str,
    stricter: fn(f64, f64) -> bool,
) {
    let Some(exclusive) = s.get(exclusive_key).filter(|v| v.is_number()).cloned() else {
        return;
    };
    let inclusive = s.get(inclusive_key).and_then(Value::as_f64);
    let keep_exclusive = match (exclusive.as_f64(), inclusive) {
        (Some(e), Some(i)) => stricter(e, i),
        _ => true,
    };
    if keep_exclusive {
        s.insert(inclusive_key.into(), exclusive);
        s.insert(exclusive_key.into(), Value::Bool(true));
    } else {
        s.remove(exclusive_key);
    }
}

/// `type: [T, "null"]` → `type: T` + `nullable: true`; several non-null
/// types → `anyOf` of one schema per type.
fn type_list(s: &mut Map<String, Value>) {
    let Some(types) = s.get("type").and_then(Value::as_array).cloned() else {
        if s.get("type").and_then(Value::as_str) == Some("null") {
            // A schema of null alone: the only value of a nullable enum.
            s.remove("type");
            s.insert("nullable".into(), Value::Bool(true));
            s.insert("enum".into(), Value::Array(vec![Value::Null]));
        }
        return;
    };
    let nullable = types.iter().any(|t| t == "null");
    let others: Vec<Value> = types.into_iter().filter(|t| t != "null").collect();
    s.remove("type");
    match others.as_slice() {
        [] => {
            s.insert("enum".into(), Value::Array(vec![Value::Null]));
        }
        [one] => {
            s.insert("type".into(), one.clone());
        }
        several => {
            let alternatives = several
                .iter()
                .map(|t| Value::Object(Map::from_iter([("type".to_string(), t.clone())])))
                .collect();
            s.insert("anyOf".into(), Value::Array(alternatives));
        }
    }
    if nullable {
        s.insert("nullable".into(), Value::Bool(true));
    }
}

/// Whether a (converted) schema is the null alternative: `{type: "null"}`,
/// rendered by [`type_list`] as `{nullable: true, enum: [null]}`.
fn is_null_schema(value: &Value) -> bool {
    let Some(s) = value.as_object() else {
        return false;
    };
    let null_enum = s.get("enum") == Some(&Value::Array(vec![Value::Null]));
    s.get("type").and_then(Value::as_str) == Some("null")
        || (null_enum && s.get("nullable") == Some(&Value::Bool(true)))
        || (null_enum && s.len() == 1)
}

/// `oneOf`/`anyOf` with null alternatives → the others + `nullable: true`.
fn null_alternatives(s: &mut Map<String, Value>, key: &str) {
    let Some(list) = s.get(key).and_then(Value::as_array) else {
        return;
    };
    if !list.iter().any(is_null_schema) {
        return;
    }
    let mut others: Vec<Value> = list
        .iter()
        .filter(|v| !is_null_schema(v))
        .cloned()
        .collect();
    s.remove(key);
    s.insert("nullable".into(), Value::Bool(true));
    if others.len() != 1 {
        if !others.is_empty() {
            s.insert(key.into(), Value::Array(others));
        } else {
            s.insert("enum".into(), Value::Array(vec![Value::Null]));
        }
        return;
    }
    let Some(Value::Object(mut alternative)) = others.pop() else {
        return;
    };
    if let Some(reference) = alternative.remove("$ref") {
        // The `$ref`'s siblings (its description) move to the outer schema.
        for (k, v) in alternative {
            s.entry(k).or_insert(v);
        }
        let only_ref = Map::from_iter([("$ref".to_string(), reference)]);
        s.insert("allOf".into(), Value::Array(vec![Value::Object(only_ref)]));
    } else {
        // An inline alternative: its keywords become the outer schema's.
        let nullable_enum = alternative.get("enum").and_then(Value::as_array).cloned();
        for (k, v) in alternative {
            s.entry(k).or_insert(v);
        }
        if let Some(mut values) = nullable_enum {
            // 3.0.3: a nullable enum lists null among its values.
            if !values.contains(&Value::Null) {
                values.push(Value::Null);
                s.insert("enum".into(), Value::Array(values));
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    /// A document whose one schema is `s`, rendered; the schema back.
    fn converted(s: Value) -> Value {
        let doc = json!({"openapi": "3.1.0", "info": {"title": "t", "version": "1"}, "paths": {}, "components": {"schemas": {"S": s}}});
        render(&doc)["components"]["schemas"]["S"].clone()
    }

    #[test]
    fn version_and_document_keywords() {
        let doc = json!({
            "openapi": "3.1.0",
            "jsonSchemaDialect": "https://json-schema.org/draft/2020-12/schema",
            "webhooks": {},
            "info": {"title": "t", "version": "1", "summary": "s", "license": {"name": "MIT", "identifier": "MIT"}},
            "paths": {},
            "components": {"pathItems": {}}
        });
        let out = render(&doc);
        assert_eq!(out["openapi"], "3.0.3");
        assert!(out.get("jsonSchemaDialect").is_none());
        assert!(out.get("webhooks").is_none());
        assert!(out["info"].get("summary").is_none());
        assert_eq!(out["info"]["license"], json!({"name": "MIT"}));
        assert_eq!(out["components"], json!({}));
    }

    #[test]
    fn numeric_exclusive_bounds_become_boolean_modifiers() {
        assert_eq!(
            converted(json!({"type": "number", "exclusiveMinimum": 0})),
            json!({"type": "number", "minimum": 0, "exclusiveMinimum": true})
        );
        assert_eq!(
            converted(json!({"type": "number", "exclusiveMaximum": 1.5})),
            json!({"type": "number", "maximum": 1.5, "exclusiveMaximum": true})
        );
        // The stricter of an exclusive and an inclusive bound is kept.
        assert_eq!(
            converted(json!({"exclusiveMinimum": 0, "minimum": 2})),
            json!({"minimum": 2})
        );
        assert_eq!(
            converted(json!({"exclusiveMinimum": 3, "minimum": 2})),
            json!({"minimum": 3, "exclusiveMinimum": true})
        );
        // Already 3.0 (boolean): untouched.
        assert_eq!(
            converted(json!({"minimum": 0, "exclusiveMinimum": true})),
            json!({"minimum": 0, "exclusiveMinimum": true})
        );
    }

    #[test]
    fn type_lists_with_null_become_nullable() {
        assert_eq!(
            converted(json!({"type": ["number", "null"], "format": "double"})),
            json!({"type": "number", "format": "double", "nullable": true})
        );
        assert_eq!(
            converted(json!({"type": ["array", "null"], "items": {"type": ["string", "null"]}})),
            json!({"type": "array", "nullable": true, "items": {"type": "string", "nullable": true}})
        );
        assert_eq!(
            converted(json!({"type": ["string", "integer"]})),
            json!({"anyOf": [{"type": "string"}, {"type": "integer"}]})
        );
    }

    #[test]
    fn null_alternative_of_a_reference_becomes_all_of_and_nullable() {
        assert_eq!(
            converted(json!({"oneOf": [
                {"$ref": "#/components/schemas/T", "description": "The T."},
                {"type": "null"}
            ]})),
            json!({"allOf": [{"$ref": "#/components/schemas/T"}], "nullable": true, "description": "The T."})
        );
        assert_eq!(
            converted(json!({"anyOf": [{"type": "null"}, {"$ref": "#/components/schemas/T"}]})),
            json!({"allOf": [{"$ref": "#/components/schemas/T"}], "nullable": true})
        );
    }

    #[test]
    fn null_alternative_of_an_inline_schema_is_merged() {
        assert_eq!(
            converted(json!({"oneOf": [{"type": "string", "enum": ["a", "b"]}, {"type": "null"}]})),
            json!({"type": "string", "enum": ["a", "b", null], "nullable": true})
        );
        assert_eq!(
            converted(
                json!({"oneOf": [{"type": "string"}, {"type": "integer"}, {"type": "null"}]})
            ),
            json!({"oneOf": [{"type": "string"}, {"type": "integer"}], "nullable": true})
        );
        // No null alternative: untouched.
        let plain = json!({"oneOf": [{"$ref": "#/components/schemas/A"}, {"$ref": "#/components/schemas/B"}]});
        assert_eq!(converted(plain.clone()), plain);
    }

    #[test]
    fn const_becomes_a_single_enum() {
        assert_eq!(
            converted(json!({"type": "string", "const": "ok"})),
            json!({"type": "string", "enum": ["ok"]})
        );
    }

    #[test]
    fn schema_examples_become_one_example_and_3_1_keywords_go() {
        assert_eq!(
            converted(json!({"type": "number", "examples": [1.5, 2.5]})),
            json!({"type": "number", "example": 1.5})
        );
        assert_eq!(
            converted(json!({
                "$schema": "https://json-schema.org/draft/2020-12/schema",
                "type": "object",
                "propertyNames": {"type": "string"},
                "additionalProperties": {"type": "string", "contentMediaType": "text/plain"}
            })),
            json!({"type": "object", "additionalProperties": {"type": "string"}})
        );
    }

    #[test]
    fn schemas_of_parameters_headers_and_bodies_are_converted() {
        let doc = json!({
            "openapi": "3.1.0", "info": {"title": "t", "version": "1"},
            "paths": {"/x": {"get": {
                "parameters": [{"name": "n", "in": "query", "schema": {"type": ["number", "null"], "exclusiveMinimum": 0}}],
                "responses": {"200": {
                    "description": "ok",
                    "headers": {"h": {"schema": {"type": ["string", "null"]}}},
                    "content": {"application/json": {"schema": {"const": 1}, "examples": {"one": {"value": 1}}}}
                }}
            }}}
        });
        let op = &render(&doc)["paths"]["/x"]["get"];
        assert_eq!(
            op["parameters"][0]["schema"],
            json!({"type": "number", "nullable": true, "minimum": 0, "exclusiveMinimum": true})
        );
        let ok = &op["responses"]["200"];
        assert_eq!(
            ok["headers"]["h"]["schema"],
            json!({"type": "string", "nullable": true})
        );
        assert_eq!(
            ok["content"]["application/json"]["schema"],
            json!({"enum": [1]})
        );
        // A media type's examples map is 3.0 as well: kept.
        assert_eq!(
            ok["content"]["application/json"]["examples"]["one"]["value"],
            1
        );
    }

    #[test]
    fn several_request_media_types_keep_json_and_say_so() {
        let doc = json!({
            "openapi": "3.1.0", "info": {"title": "t", "version": "1"},
            "paths": {"/b": {"post": {
                "description": "A batch.",
                "requestBody": {"content": {
                    "application/json": {"schema": {"type": "object"}},
                    "application/vnd.apache.arrow.stream": {"schema": {"type": "string", "contentMediaType": "application/vnd.apache.arrow.stream"}}
                }},
                "responses": {"200": {"description": "ok"}}
            }}}
        });
        let op = &render(&doc)["paths"]["/b"]["post"];
        let content = op["requestBody"]["content"].as_object().expect("content");
        assert_eq!(content.keys().collect::<Vec<_>>(), ["application/json"]);
        let description = op["description"].as_str().expect("description");
        assert!(description.starts_with("A batch.\n\n"), "{description}");
        assert!(
            description.contains("`application/vnd.apache.arrow.stream`"),
            "{description}"
        );
    }

    #[test]
    fn default_response_becomes_the_error_ranges() {
        let error =
            json!({"application/json": {"schema": {"$ref": "#/components/schemas/ErrorBody"}}});
        let doc = json!({
            "openapi": "3.1.0", "info": {"title": "t", "version": "1"},
            "paths": {
                "/x": {"get": {"responses": {
                    "200": {"description": "ok", "content": {"application/json": {"schema": {"type": "object"}}}},
                    "422": {"description": "Invalid.", "content": error},
                    "default": {"description": "Any other error.", "content": error}
                }}},
                "/h": {"get": {"responses": {
                    "200": {"description": "ok"},
                    "5XX": {"description": "Server error."},
                    "default": {"description": "Any other error.", "content": error}
                }}}
            }
        });
        let out = render(&doc);
        let responses = out["paths"]["/x"]["get"]["responses"]
            .as_object()
            .expect("responses");
        assert_eq!(
            responses.keys().collect::<Vec<_>>(),
            ["200", "422", "4XX", "5XX"]
        );
        let other = json!({"description": "Any other error.", "content": error});
        assert_eq!(responses["4XX"], other);
        assert_eq!(responses["5XX"], other);
        assert_eq!(responses["422"]["description"], "Invalid.");
        // A range of its own is kept.
        let responses = &out["paths"]["/h"]["get"]["responses"];
        assert!(responses.get("default").is_none());
        assert_eq!(responses["4XX"], other);
        assert_eq!(responses["5XX"], json!({"description": "Server error."}));
    }

    /// The rendering of the service's document uses 3.0 keywords only.
    #[test]
    fn the_service_document_renders_without_3_1_constructs() {
        let text = openapi_3_0_json();
        let out: Value = serde_json::from_str(&text).expect("JSON");
        assert_eq!(out["openapi"], "3.0.3");
        fn check(value: &Value, path: &str, found: &mut Vec<String>) {
            match value {
                Value::Object(map) => {
                    for (k, v) in map {
                        let here = format!("{path}/{k}");
                        let bad = match k.as_str() {
                            "type" => !v.is_string(),
                            "exclusiveMinimum" | "exclusiveMaximum" => !v.is_boolean(),
                            "const" | "propertyNames" | "$schema" | "contentMediaType" => true,
                            _ => false,
                        };
                        if bad {
                            found.push(here.clone());
                        }
                        check(v, &here, found);
                    }
                }
                Value::Array(items) => {
                    for (i, v) in items.iter().enumerate() {
                        check(v, &format!("{path}/{i}"), found);
                    }
                }
                _ => {}
            }
        }
        let mut found = Vec::new();
        check(&out["components"], "components", &mut found);
        check(&out["paths"], "paths", &mut found);
        assert!(found.is_empty(), "3.1 constructs left: {found:?}");
        assert!(!text.contains("\"type\": \"null\""));
    }
}
