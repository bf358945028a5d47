//! Reading a recording's messages back for a test, each checked against its channel's schema.

use std::collections::HashMap;

use serde_json::Value;

/// One message of a recording: its channel's topic and schema name, log time and JSON.
pub struct Message {
    pub topic: String,
    pub schema: String,
    pub log_time: u64,
    pub value: Value,
}

/// Every message of the MCAP `bytes` in file order, each asserted valid against its channel's
/// JSON Schema (itself asserted a valid JSON Schema), with log times that never go back on
/// a channel.
pub fn validated_messages(bytes: &[u8]) -> Vec<Message> {
    let mut validators: HashMap<u16, jsonschema::Validator> = HashMap::new();
    let mut last: HashMap<String, u64> = HashMap::new();
    let mut out = Vec::new();
    for m in mcap::MessageStream::new(bytes).expect("the bytes start as MCAP") {
        let m = m.expect("every message reads");
        let schema = m.channel.schema.as_ref().expect("every channel has a schema");
        let validator = validators.entry(schema.id).or_insert_with(|| {
            let doc: Value = serde_json::from_slice(&schema.data).expect("the schema is JSON");
            jsonschema::meta::validate(&doc).expect("a valid JSON Schema");
            jsonschema::validator_for(&doc).expect("the schema compiles")
        });
        let value: Value = serde_json::from_slice(&m.data).expect("the message is JSON");
        if let Err(e) = validator.validate(&value) {
            panic!("{} at {} ns: {e} (at {})", m.channel.topic, m.log_time, e.instance_path());
        }
        let before = last.insert(m.channel.topic.clone(), m.log_time);
        assert!(
            before.is_none_or(|t| t <= m.log_time),
            "{}: time goes back at {} ns",
            m.channel.topic,
            m.log_time
        );
        out.push(Message {
            topic: m.channel.topic.clone(),
            schema: schema.name.clone(),
            log_time: m.log_time,
            value,
        });
    }
    out
}
