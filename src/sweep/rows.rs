//! One row per run: its keys, its status and its metrics, written as CSV or
//! JSON lines and read back (so shards' outputs can be summarised together).

use crate::sim::metrics::RobotReport;
use serde::{Deserialize, Serialize};
use std::io::Write;

/// How a run ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Status {
    /// It ran; its metrics are in the row.
    Ok,
    /// Its variant had no valid draw (the reason is in `error`).
    Invalid,
    /// It could not run (a robot could not plan with the grid's parameters).
    Failed,
    /// The simulation panicked (a bug: please report it).
    Panicked,
}

impl Status {
    /// The name written in the rows.
    pub fn name(self) -> &'static str {
        match self {
            Status::Ok => "ok",
            Status::Invalid => "invalid",
            Status::Failed => "failed",
            Status::Panicked => "panicked",
        }
    }

    fn parse(s: &str) -> Result<Status, String> {
        [Status::Ok, Status::Invalid, Status::Failed, Status::Panicked]
            .into_iter()
            .find(|x| x.name() == s)
            .ok_or_else(|| format!("status {s:?} is not ok, invalid, failed or panicked"))
    }
}

/// The metrics of a run, in row order, with what each one is. For a scene of
/// several robots a run's value is the mean over its robots unless said.
pub const METRICS: &[(&str, &str)] = &[
    ("robots", "robots in the scene"),
    ("reached", "robots at their goal (count)"),
    ("arrived_in_time", "robots at their goal within 3 x first plan / 0.15 m/s + 60 s (count)"),
    ("stuck", "robots stuck at the end: no progress for over 20 s or turning in place for over 10 s (count)"),
    ("collisions", "collisions (sum over robots, parked and unplanned robots included)"),
    ("time_s", "last arrival, s (only when every robot arrived)"),
    ("sim_time_s", "simulated time, s"),
    ("path_length_m", "distance travelled, m"),
    ("cross_track_rms_m", "RMS cross-track error, m"),
    ("cross_track_max_m", "largest cross-track error, m (max over robots)"),
    ("min_clearance_m", "smallest clearance, m (min over robots)"),
    ("security_zone_time_s", "time with something in the security zone, s"),
    ("recovery_time_s", "longest completed recovery, s (max over robots that had one)"),
    ("excursions", "completed excursions (sum over robots)"),
    ("omega_sign_reversals", "angular speed sign reversals"),
    ("omega_dot_rms", "RMS angular acceleration, rad/s^2"),
    ("excess_turning_rad", "excess turning, rad"),
    ("turn_in_place_max_s", "longest stretch of turning in place, s (max over robots)"),
    ("no_progress_max_s", "longest stretch without progress along the path, s (max over robots)"),
    ("first_plan_length_m", "length of the first plan, m"),
];

/// The position of a metric in [`METRICS`] (and in [`Row::metrics`]).
pub fn metric_index(name: &str) -> Option<usize> {
    METRICS.iter().position(|(n, _)| *n == name)
}

/// One run's row.
#[derive(Clone, Debug, PartialEq)]
pub struct Row {
    /// Its number in the whole sweep's run list, from 0.
    pub index: usize,
    /// Runs in the whole sweep.
    pub of: usize,
    /// Scene label.
    pub scene: String,
    /// Variant number (0: as written).
    pub variant: u32,
    /// Draws the variant took.
    pub draws: u32,
    /// Controller name.
    pub controller: String,
    /// World seed.
    pub seed: u64,
    /// The grid point: (parameter, value).
    pub set: Vec<(String, String)>,
    /// How the run ended.
    pub status: Status,
    /// Why it did not run ("" when it did).
    pub error: String,
    /// The values of [`METRICS`] (empty unless the status is ok; None where undefined).
    pub metrics: Vec<Option<f64>>,
}

impl Row {
    /// A metric by name (None when undefined or not run).
    pub fn metric(&self, name: &str) -> Option<f64> {
        self.metrics.get(metric_index(name)?).copied().flatten()
    }
}

fn mean(rs: &[RobotReport], f: impl Fn(&RobotReport) -> f64) -> f64 {
    rs.iter().map(f).sum::<f64>() / rs.len() as f64
}

/// The mean first plan length over the robots that planned (None if none did).
fn planned_mean(rs: &[RobotReport]) -> Option<f64> {
    let ls: Vec<f64> = rs.iter().filter_map(|r| r.first_plan_length_m).collect();
    (!ls.is_empty()).then(|| ls.iter().sum::<f64>() / ls.len() as f64)
}

/// A run's metrics from its robots' reports and the simulated time `t` (in [`METRICS`] order).
pub fn metrics_of(rs: &[RobotReport], t: f64) -> Vec<Option<f64>> {
    let all_reached = rs.iter().all(|r| r.reached_goal);
    let last = rs.iter().filter_map(|r| r.time_to_goal_s).fold(f64::NEG_INFINITY, f64::max);
    let recovery =
        rs.iter().filter_map(|r| r.recovery_time_s).fold(None, |m: Option<f64>, x| Some(m.map_or(x, |m| m.max(x))));
    vec![
        Some(rs.len() as f64),
        Some(rs.iter().filter(|r| r.reached_goal).count() as f64),
        Some(rs.iter().filter(|r| r.arrived_in_time).count() as f64),
        Some(rs.iter().filter(|r| r.stuck).count() as f64),
        Some(rs.iter().map(|r| f64::from(r.collisions)).sum()),
        if all_reached && !rs.is_empty() { Some(last) } else { None },
        Some(t),
        Some(mean(rs, |r| r.path_length_m)),
        Some(mean(rs, |r| r.cross_track_rms_m)),
        Some(rs.iter().map(|r| r.cross_track_max_m).fold(f64::NEG_INFINITY, f64::max)),
        Some(rs.iter().map(|r| r.min_clearance_m).fold(f64::INFINITY, f64::min)),
        Some(mean(rs, |r| r.security_zone_time_s)),
        recovery,
        Some(rs.iter().map(|r| f64::from(r.excursions)).sum()),
        Some(mean(rs, |r| f64::from(r.omega_sign_reversals))),
        Some(mean(rs, |r| r.omega_dot_rms)),
        Some(mean(rs, |r| r.excess_turning_rad)),
        Some(rs.iter().map(|r| r.turn_in_place_max_s).fold(f64::NEG_INFINITY, f64::max)),
        Some(rs.iter().map(|r| r.no_progress_max_s).fold(f64::NEG_INFINITY, f64::max)),
        planned_mean(rs),
    ]
    // A value that is not a finite number (the least clearance of robots that
    // never moved, say) is missing: JSON has no infinity, and so CSV, JSON
    // lines and the summary read the same.
    .into_iter()
    .map(|m| m.filter(|x| x.is_finite()))
    .collect()
}

/// The version of the rows' layout, written last in every row (the `schema`
/// column, and key, so that the index stays first for `sort -n`). Rows written before the field existed have the layout of
/// version 1 and are read as such; rows of another version are refused.
pub const ROW_SCHEMA: u32 = 1;

/// Prefix of a grid parameter's column.
const SET_PREFIX: &str = "set:";
/// The key columns before the grid's.
const KEYS: [&str; 7] = ["index", "of", "scene", "variant", "draws", "controller", "seed"];

/// The output format of the rows.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    /// Comma-separated, a header first.
    Csv,
    /// One JSON object a line.
    Jsonl,
}

/// The CSV header of a sweep with grid parameters `set_names`.
pub fn csv_header(set_names: &[String]) -> Vec<String> {
    let mut h: Vec<String> = KEYS.iter().map(|s| s.to_string()).collect();
    h.extend(set_names.iter().map(|n| format!("{SET_PREFIX}{n}")));
    h.push("status".into());
    h.extend(METRICS.iter().map(|(n, _)| n.to_string()));
    h.push("error".into());
    h.push("schema".into());
    h
}

fn num(x: Option<f64>) -> String {
    // Display of f64 is the shortest text that reads back to the same bits.
    x.map_or(String::new(), |x| x.to_string())
}

impl Row {
    /// The row as CSV fields, in [`csv_header`] order.
    pub fn csv_fields(&self) -> Vec<String> {
        let mut f = vec![
            self.index.to_string(),
            self.of.to_string(),
            self.scene.clone(),
            self.variant.to_string(),
            self.draws.to_string(),
            self.controller.clone(),
            self.seed.to_string(),
        ];
        f.extend(self.set.iter().map(|(_, v)| v.clone()));
        f.push(self.status.name().into());
        f.extend((0..METRICS.len()).map(|i| num(self.metrics.get(i).copied().flatten())));
        f.push(self.error.clone());
        f.push(ROW_SCHEMA.to_string());
        f
    }

    /// The row as one line of JSON, its keys in [`csv_header`] order (the grid as a `set` object).
    pub fn json_line(&self) -> String {
        let j = |v: serde_json::Value| v.to_string();
        let set: serde_json::Map<String, serde_json::Value> =
            self.set.iter().map(|(n, v)| (n.clone(), v.clone().into())).collect();
        let mut parts = vec![
            ("index", j(self.index.into())),
            ("of", j(self.of.into())),
            ("scene", j(self.scene.clone().into())),
            ("variant", j(self.variant.into())),
            ("draws", j(self.draws.into())),
            ("controller", j(self.controller.clone().into())),
            ("seed", j(self.seed.into())),
            ("set", j(set.into())),
            ("status", j(self.status.name().into())),
        ];
        for (i, (name, _)) in METRICS.iter().enumerate() {
            let v = self.metrics.get(i).copied().flatten();
            parts.push((name, j(v.map_or(serde_json::Value::Null, |x| x.into()))));
        }
        parts.push(("error", j(self.error.clone().into())));
        parts.push(("schema", j(ROW_SCHEMA.into())));
        let body: Vec<String> = parts.iter().map(|(k, v)| format!("\"{k}\":{v}")).collect();
        format!("{{{}}}", body.join(","))
    }
}

/// Writes rows as they come, flushed after each.
pub struct RowWriter {
    out: RowOut,
}

enum RowOut {
    Csv(Box<csv::Writer<Box<dyn Write>>>),
    Jsonl(Box<dyn Write>),
}

impl RowWriter {
    /// A writer of `format` to `out`; a CSV one writes its header at once.
    pub fn new(format: Format, out: Box<dyn Write>, set_names: &[String]) -> std::io::Result<RowWriter> {
        let out = match format {
            Format::Csv => {
                let mut w = csv::WriterBuilder::new().from_writer(out);
                w.write_record(csv_header(set_names))?;
                w.flush()?;
                RowOut::Csv(Box::new(w))
            }
            Format::Jsonl => RowOut::Jsonl(out),
        };
        Ok(RowWriter { out })
    }

    /// Writes one row and flushes it.
    pub fn write(&mut self, row: &Row) -> std::io::Result<()> {
        match &mut self.out {
            RowOut::Csv(w) => {
                w.write_record(row.csv_fields())?;
                w.flush()
            }
            RowOut::Jsonl(w) => {
                writeln!(w, "{}", row.json_line())?;
                w.flush()
            }
        }
    }
}

/// A row's fields by column name.
type Get<'a> = &'a dyn Fn(&str) -> Option<String>;

fn field(get: Get, name: &str) -> Result<String, String> {
    get(name).ok_or_else(|| format!("no {name:?} column"))
}

fn parse_field<T: std::str::FromStr>(get: Get, name: &str) -> Result<T, String> {
    let s = field(get, name)?;
    s.parse().map_err(|_| format!("{name}: {s:?} is not a whole number"))
}

/// A row from its fields by column name (`get`), with the grid's names `set_names`.
fn row_from(get: Get, set_names: &[String]) -> Result<Row, String> {
    if let Some(v) = get("schema") {
        if v != ROW_SCHEMA.to_string() {
            return Err(format!("rows of schema {v:?}; this avi reads schema {ROW_SCHEMA}"));
        }
    }
    let mut metrics = vec![];
    for (name, _) in METRICS {
        let s = field(get, name)?;
        metrics.push(if s.is_empty() {
            None
        } else {
            Some(s.parse::<f64>().map_err(|_| format!("{name}: {s:?} is not a number"))?)
        });
    }
    let status = Status::parse(&field(get, "status")?)?;
    if status != Status::Ok {
        metrics.clear();
    }
    let mut set = vec![];
    for n in set_names {
        set.push((n.clone(), field(get, &format!("{SET_PREFIX}{n}"))?));
    }
    Ok(Row {
        index: parse_field(get, "index")?,
        of: parse_field(get, "of")?,
        scene: field(get, "scene")?,
        variant: parse_field(get, "variant")?,
        draws: parse_field(get, "draws")?,
        controller: field(get, "controller")?,
        seed: parse_field(get, "seed")?,
        set,
        status,
        error: field(get, "error")?,
        metrics,
    })
}

/// Reads rows back from the text of a CSV or JSON-lines file (told apart by
/// its first character); errors name `origin` and the line.
pub fn read_rows(text: &str, origin: &str) -> Result<Vec<Row>, String> {
    if text.trim_start().starts_with('{') {
        read_jsonl(text, origin)
    } else {
        read_csv(text, origin)
    }
}

fn read_csv(text: &str, origin: &str) -> Result<Vec<Row>, String> {
    let mut r = csv::ReaderBuilder::new().from_reader(text.as_bytes());
    let header: Vec<String> = r.headers().map_err(|e| format!("{origin}: {e}"))?.iter().map(str::to_string).collect();
    if header.first().map(String::as_str) != Some("index") {
        return Err(format!("{origin}: not the rows of a sweep (the header does not start with \"index\")"));
    }
    let set_names: Vec<String> = header.iter().filter_map(|h| h.strip_prefix(SET_PREFIX)).map(str::to_string).collect();
    let mut rows = vec![];
    for rec in r.records() {
        let rec = rec.map_err(|e| format!("{origin}: {e}"))?;
        let line = rec.position().map_or(0, |p| p.line());
        let get = |name: &str| header.iter().position(|h| h == name).and_then(|i| rec.get(i)).map(str::to_string);
        rows.push(row_from(&get, &set_names).map_err(|e| format!("{origin}: line {line}: {e}"))?);
    }
    Ok(rows)
}

fn read_jsonl(text: &str, origin: &str) -> Result<Vec<Row>, String> {
    let mut rows = vec![];
    for (i, line) in text.lines().enumerate().filter(|(_, l)| !l.trim().is_empty()) {
        let at = |e: String| format!("{origin}: line {}: {e}", i + 1);
        let v: serde_json::Map<String, serde_json::Value> =
            serde_json::from_str(line).map_err(|e| at(e.to_string()))?;
        let set = match v.get("set") {
            Some(serde_json::Value::Object(m)) => m.clone(),
            _ => return Err(at("no \"set\" object".into())),
        };
        let set_names: Vec<String> = set.keys().cloned().collect();
        // Every field as text, as the CSV reader sees it.
        let mut texts: Vec<(String, String)> = vec![];
        for (k, x) in v.iter().filter(|(k, _)| k.as_str() != "set") {
            texts.push((k.clone(), text_of(x).map_err(|e| at(format!("{k}: {e}")))?));
        }
        for (k, x) in &set {
            texts.push((format!("{SET_PREFIX}{k}"), text_of(x).map_err(|e| at(format!("set.{k}: {e}")))?));
        }
        let get = |name: &str| texts.iter().find(|(k, _)| k == name).map(|(_, t)| t.clone());
        rows.push(row_from(&get, &set_names).map_err(at)?);
    }
    Ok(rows)
}

fn text_of(v: &serde_json::Value) -> Result<String, String> {
    match v {
        serde_json::Value::Null => Ok(String::new()),
        serde_json::Value::String(s) => Ok(s.clone()),
        serde_json::Value::Number(n) => Ok(n.to_string()),
        other => Err(format!("{other} is neither a number, a string nor null")),
    }
}
