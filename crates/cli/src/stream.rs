//! Batch outputs written as they are produced: a JSON document `{ …, "results": [ … ] }` whose
//! results are serialised one at a time, so that memory stays that of one case however many
//! cases the input holds. The bytes are those `serde_json::to_string_pretty` gives for the whole
//! document (keys in sorted order, two-space indentation).

use std::io::Write;

use anyhow::Result;
use serde::Serialize;
use serde_json::Value;

/// A JSON object with one list written item by item ([`JsonList::push`]) between its other
/// fields.
pub(crate) struct JsonList<'a> {
    out: &'a mut dyn Write,
    /// The fields that sort after the list's key, written by [`finish`](Self::finish).
    after: Vec<(String, Value)>,
    count: usize,
}

/// `value` pretty-printed as a field value at the depth of a top-level field.
fn nested(value: &impl Serialize, indent: &str) -> Result<String> {
    Ok(serde_json::to_string_pretty(value)?.replace('\n', &format!("\n{indent}")))
}

impl<'a> JsonList<'a> {
    /// Starts the document with `fields` and the list named `key` (not among `fields`).
    pub(crate) fn begin(
        out: &'a mut dyn Write,
        fields: Vec<(&str, Value)>,
        key: &str,
    ) -> Result<Self> {
        let mut fields: Vec<(String, Value)> =
            fields.into_iter().map(|(k, v)| (k.to_owned(), v)).collect();
        fields.sort_by(|a, b| a.0.cmp(&b.0));
        let split = fields.partition_point(|(k, _)| k.as_str() < key);
        let after = fields.split_off(split);
        writeln!(out, "{{")?;
        for (k, v) in &fields {
            writeln!(out, "  {}: {},", serde_json::to_string(k)?, nested(v, "  ")?)?;
        }
        write!(out, "  {}: [", serde_json::to_string(key)?)?;
        Ok(JsonList { out, after, count: 0 })
    }

    /// Writes the next item of the list.
    pub(crate) fn push(&mut self, item: &impl Serialize) -> Result<()> {
        let separator = if self.count == 0 { "\n" } else { ",\n" };
        write!(self.out, "{separator}    {}", nested(item, "    ")?)?;
        self.count += 1;
        Ok(())
    }

    /// Closes the list and writes the fields after it.
    pub(crate) fn finish(self) -> Result<()> {
        if self.count > 0 {
            write!(self.out, "\n  ]")?;
        } else {
            write!(self.out, "]")?;
        }
        for (k, v) in &self.after {
            write!(self.out, ",\n  {}: {}", serde_json::to_string(k)?, nested(v, "  ")?)?;
        }
        writeln!(self.out, "\n}}")?;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The streamed document is byte for byte the whole document pretty-printed.
    #[test]
    fn streamed_documents_equal_the_pretty_printed_whole() {
        for n in [0usize, 1, 3] {
            let items: Vec<Value> = (0..n)
                .map(
                    |k| serde_json::json!({"q": [k as f64, 0.5], "name": "x", "m": [[1.0], [2.0]]}),
                )
                .collect();
            let fields = || {
                vec![
                    ("robot", Value::from("r")),
                    ("joint_names", serde_json::json!(["a", "b"])),
                    ("floating", Value::from(false)),
                    ("zeta", serde_json::json!({"k": 1})),
                ]
            };
            let mut whole = serde_json::Map::new();
            for (k, v) in fields() {
                whole.insert(k.to_owned(), v);
            }
            whole.insert("results".to_owned(), Value::from(items.clone()));
            let want = format!("{}\n", serde_json::to_string_pretty(&whole).unwrap());
            let mut got = Vec::new();
            let mut list = JsonList::begin(&mut got, fields(), "results").unwrap();
            for item in &items {
                list.push(item).unwrap();
            }
            list.finish().unwrap();
            assert_eq!(String::from_utf8(got).unwrap(), want, "{n} items");
        }
    }
}
