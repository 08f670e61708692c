//! A bag's listing ([`RecordingListing`], the report's): what reading its tf and topics found.

use super::source::{Damage, TopicSummary};
use crate::{ListedEdge, ListedTopic, RecordingListing};

impl RecordingListing {
    /// The listing of a recording `recording` (as named) in `format`, from what reading it found:
    /// its files, topics, tf tree and damage.
    pub fn new(
        recording: &str,
        format: &str,
        files: &[std::path::PathBuf],
        topics: &[TopicSummary],
        tree: &handeye::timeline::TfTree,
        damage: Option<&Damage>,
    ) -> RecordingListing {
        use handeye::timeline::{NS, TfEdgeKind};
        let seconds = |ns: i64| ns as f64 / NS;
        let read: Vec<&TopicSummary> = topics.iter().filter(|t| t.count > 0).collect();
        let first = read.iter().map(|t| t.first_ns).min();
        let last = read.iter().map(|t| t.last_ns).max();
        RecordingListing {
            recording: recording.to_string(),
            format: format.to_string(),
            files: files.iter().map(|f| f.display().to_string()).collect(),
            span_s: first.zip(last).map(|(a, b)| [seconds(a), seconds(b)]),
            topics: topics
                .iter()
                .map(|t| ListedTopic {
                    name: t.name.clone(),
                    msg_type: t.msg_type.clone(),
                    messages: t.count,
                    rate_hz: (t.count > 1 && t.last_ns > t.first_ns)
                        .then(|| (t.count - 1) as f64 / seconds(t.last_ns - t.first_ns)),
                })
                .collect(),
            tf: tree
                .edges()
                .map(|e| {
                    let (samples, span_s) = match e.kind {
                        TfEdgeKind::Static => (0, None),
                        TfEdgeKind::Dynamic {
                            samples,
                            first_ns,
                            last_ns,
                        } => (samples, (samples > 0).then(|| [seconds(first_ns), seconds(last_ns)])),
                    };
                    ListedEdge {
                        parent: e.parent.to_string(),
                        child: e.child.to_string(),
                        is_static: e.kind == TfEdgeKind::Static,
                        samples,
                        span_s,
                    }
                })
                .collect(),
            damage: damage.map(|d| d.to_string()),
        }
    }
}
