//! rosbag2's sqlite3 storage (`.db3`, the default before Iron): the `topics` and `messages`
//! tables, read in the order of their timestamps through `rusqlite` (on the system's SQLite, whose
//! headers Debian's `libsqlite3-dev` brings: the bundled amalgamation would compile for 40 s of the
//! CI's budget), and written for the project's own bags.

use super::source::{BagError, Damage, Found, Source, Visit};
use super::wire::Encoding;
use rusqlite::{Connection, OpenFlags};
use std::collections::HashMap;

/// SQLite's magic, the first 16 bytes of a database file.
pub(crate) const MAGIC: &[u8; 16] = b"SQLite format 3\0";

fn problem(file: &str, e: rusqlite::Error) -> BagError {
    BagError::whole(file, format!("sqlite3: {e}"))
}

/// Reads a rosbag2 sqlite3 file, messages in timestamp order; topics `wanted` refuses are not read
/// at all (their blobs stay on disk).
pub(crate) fn read(
    file: &str,
    path: &std::path::Path,
    wanted: &dyn Fn(&str) -> bool,
    visit: &mut Visit,
) -> Result<(Found, Option<Damage>), BagError> {
    let db = Connection::open_with_flags(path, OpenFlags::SQLITE_OPEN_READ_ONLY | OpenFlags::SQLITE_OPEN_NO_MUTEX)
        .map_err(|e| problem(file, e))?;
    let mut found = Found::default();
    let mut topics: HashMap<i64, (String, String, Encoding)> = HashMap::new();
    {
        let mut q = db
            .prepare("SELECT id, name, type, serialization_format FROM topics")
            .map_err(|e| problem(file, e))?;
        let rows = q
            .query_map([], |r| {
                Ok((
                    r.get::<_, i64>(0)?,
                    r.get::<_, String>(1)?,
                    r.get::<_, String>(2)?,
                    r.get::<_, String>(3)?,
                ))
            })
            .map_err(|e| problem(file, e))?;
        for row in rows {
            let (id, name, msg_type, format) = row.map_err(|e| problem(file, e))?;
            let msg_type = super::messages::ros2_type(&msg_type);
            found.topic(&name, &msg_type);
            if format == "cdr" {
                topics.insert(id, (name, msg_type, Encoding::Cdr));
            }
        }
    }
    // Counts and spans of every topic, without reading a blob.
    {
        let mut q = db
            .prepare("SELECT topic_id, COUNT(*), MIN(timestamp), MAX(timestamp) FROM messages GROUP BY topic_id")
            .map_err(|e| problem(file, e))?;
        let rows = q
            .query_map([], |r| {
                Ok((
                    r.get::<_, i64>(0)?,
                    r.get::<_, i64>(1)?,
                    r.get::<_, i64>(2)?,
                    r.get::<_, i64>(3)?,
                ))
            })
            .map_err(|e| problem(file, e))?;
        for row in rows {
            let (id, n, first, last) = match row {
                Ok(row) => row,
                Err(e) => {
                    return Ok((
                        found,
                        Some(Damage::whole(file, format!("sqlite3: {e}; read up to here"))),
                    ));
                }
            };
            if let Some((name, _, _)) = topics.get(&id) {
                found.span(name, n as u64, first, last);
            }
        }
    }
    let ids: Vec<String> = topics
        .iter()
        .filter(|(_, (name, msg_type, _))| wanted(name) || msg_type.is_empty())
        .map(|(id, _)| id.to_string())
        .collect();
    if ids.is_empty() {
        return Ok((found, None));
    }
    let sql = format!(
        "SELECT topic_id, timestamp, data, id FROM messages WHERE topic_id IN ({}) ORDER BY timestamp, id",
        ids.join(",")
    );
    let mut q = db.prepare(&sql).map_err(|e| problem(file, e))?;
    let mut rows = q.query([]).map_err(|e| problem(file, e))?;
    loop {
        let row = match rows.next() {
            Ok(Some(row)) => row,
            Ok(None) => break,
            Err(e) => {
                return Ok((
                    found,
                    Some(Damage::whole(file, format!("sqlite3: {e}; read up to here"))),
                ));
            }
        };
        let got = (|| -> rusqlite::Result<(i64, i64, &[u8], i64)> {
            Ok((row.get(0)?, row.get(1)?, row.get_ref(2)?.as_blob()?, row.get(3)?))
        })();
        let (topic_id, timestamp, data, id) = match got {
            Ok(got) => got,
            Err(e) => {
                return Ok((
                    found,
                    Some(Damage::whole(file, format!("sqlite3: {e}; read up to here"))),
                ));
            }
        };
        if let Some((topic, msg_type, encoding)) = topics.get(&topic_id) {
            visit(Source {
                topic,
                msg_type,
                encoding: *encoding,
                log_time_ns: timestamp,
                data,
                place: format!("message {id}"),
            })?;
        }
    }
    Ok((found, None))
}

/// Writes a rosbag2 sqlite3 file with rosbag2's schema (the tables, not its QoS profiles).
pub(crate) struct SqliteWriter {
    db: Connection,
}

impl SqliteWriter {
    pub(crate) fn create(path: &std::path::Path) -> rusqlite::Result<Self> {
        let db = Connection::open(path)?;
        db.execute_batch(
            "CREATE TABLE schema(schema_version INTEGER PRIMARY KEY, ros_distro TEXT NOT NULL);
             INSERT INTO schema VALUES (3, 'humble');
             CREATE TABLE metadata(id INTEGER PRIMARY KEY, metadata_version INTEGER NOT NULL, metadata TEXT NOT NULL);
             CREATE TABLE topics(id INTEGER PRIMARY KEY, name TEXT NOT NULL, type TEXT NOT NULL,
                 serialization_format TEXT NOT NULL, offered_qos_profiles TEXT NOT NULL);
             CREATE TABLE messages(id INTEGER PRIMARY KEY, topic_id INTEGER NOT NULL, timestamp INTEGER NOT NULL,
                 data BLOB NOT NULL);
             CREATE INDEX timestamp_idx ON messages (timestamp ASC);
             BEGIN;",
        )?;
        Ok(SqliteWriter { db })
    }

    pub(crate) fn channel(&mut self, id: u16, topic: &str, msg_type: &str) -> rusqlite::Result<()> {
        self.db.execute(
            "INSERT INTO topics VALUES (?1, ?2, ?3, 'cdr', '')",
            rusqlite::params![i64::from(id), topic, msg_type],
        )?;
        Ok(())
    }

    pub(crate) fn message(&mut self, channel: u16, log_time_ns: i64, data: &[u8]) -> rusqlite::Result<()> {
        self.db.execute(
            "INSERT INTO messages (topic_id, timestamp, data) VALUES (?1, ?2, ?3)",
            rusqlite::params![i64::from(channel), log_time_ns, data],
        )?;
        Ok(())
    }

    pub(crate) fn finish(self) -> rusqlite::Result<()> {
        self.db.execute_batch("COMMIT;")
    }
}
