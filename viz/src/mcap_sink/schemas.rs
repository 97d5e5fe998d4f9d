//! The JSON Schemas of the channels, derived from the message types with `schemars` (draft
//! 2020-12; objects closed: `additionalProperties: false`), with the schema names used in the
//! recording. Every recorded message validates against its channel's schema (checked in the
//! tests with an independent validator, and in CI by Python's `jsonschema`).

use super::*;
use serde_json::Value;

/// The schema of `T` titled `title`.
fn schema<T: schemars::JsonSchema>(title: &str) -> Value {
    let mut v = schemars::schema_for!(T).to_value();
    if let Some(o) = v.as_object_mut() {
        o.insert("title".into(), Value::String(title.into()));
    }
    v
}

/// The JSON Schemas of the channels, by topic: (topic, schema name, schema).
pub fn schemas() -> Vec<(&'static str, &'static str, Value)> {
    vec![
        (TOPIC_STUDY, "wingdiv.Study", schema::<StudyMessage>("wingdiv.Study")),
        (TOPIC_MODEL, "wingdiv.Model", schema::<ModelMessage>("wingdiv.Model")),
        (
            TOPIC_CASE_DEFINITION,
            "wingdiv.CaseDefinition",
            schema::<CaseDefinitionMessage>("wingdiv.CaseDefinition"),
        ),
        (
            TOPIC_CASE_RESULT,
            "wingdiv.CaseResult",
            schema::<CaseResultMessage>("wingdiv.CaseResult"),
        ),
        (
            TOPIC_CASE_FLUTTER,
            "wingdiv.CaseFlutter",
            schema::<FlutterMessage>("wingdiv.CaseFlutter"),
        ),
        (
            TOPIC_SUMMARY,
            "wingdiv.Summary",
            schema::<SummaryMessage>("wingdiv.Summary"),
        ),
        (TOPIC_LOG, "foxglove.Log", schema::<LogMessage>("foxglove.Log")),
    ]
}
