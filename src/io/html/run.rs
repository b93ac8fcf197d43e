//! The run report page: banner, figures and parameters here; the history, frames, debris and
//! timeline sections in [`super::sections`].

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use serde_json::Value;

use super::page::{document, escape, num, pairs, table};
use super::sections;
use crate::io::{atomic, IoError};

/// What the page knows of the run directory.
pub(super) struct RunDir {
    /// The run directory.
    pub dir: PathBuf,
    /// `summary.json`, when present and valid.
    pub summary: Option<Value>,
    /// Why `summary.json` could not be used (absent, unreadable, invalid).
    pub summary_problem: Option<String>,
}

impl RunDir {
    fn open(dir: &Path) -> RunDir {
        let (summary, summary_problem) = match read_json(&dir.join("summary.json")) {
            Ok(v) => (Some(v), None),
            Err(why) => (None, Some(why)),
        };
        RunDir {
            dir: dir.to_path_buf(),
            summary,
            summary_problem,
        }
    }

    /// A key of `summary.json`.
    pub fn get(&self, key: &str) -> Option<&Value> {
        self.summary.as_ref().and_then(|s| s.get(key))
    }

    /// A number of `summary.json`.
    pub fn f64(&self, key: &str) -> Option<f64> {
        self.get(key).and_then(Value::as_f64)
    }
}

/// `path` as JSON, or why not (absent, unreadable, invalid).
pub(super) fn read_json(path: &Path) -> Result<Value, String> {
    let name = path
        .file_name()
        .map_or(String::new(), |f| f.to_string_lossy().into_owned());
    match std::fs::read(path) {
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Err(format!("no {name}")),
        Err(e) => Err(format!("{name} is unreadable ({e})")),
        Ok(b) => serde_json::from_slice(&b).map_err(|e| format!("{name} is not valid JSON ({e})")),
    }
}

/// The HTML text of the report of the run in `dir`.
pub fn render_run_report(dir: &Path) -> String {
    let run = RunDir::open(dir);
    let name = run
        .get("name")
        .and_then(Value::as_str)
        .map(str::to_string)
        .unwrap_or_else(|| {
            dir.file_name()
                .map_or("run".into(), |f| f.to_string_lossy().into_owned())
        });
    let mut body = String::new();
    let _ = writeln!(body, "<h1>{}</h1>", escape(&name));
    let _ = writeln!(
        body,
        "<p>Run directory <code>{}</code>{}</p>",
        escape(&dir.display().to_string()),
        run.get("deck")
            .and_then(Value::as_str)
            .map_or(String::new(), |d| format!(
                ", deck <code>{}</code>",
                escape(d)
            ))
    );
    body.push_str(&banner(&run));
    body.push_str(&figures(&run));
    body.push_str(&parameters(&run));
    body.push_str(&sections::history(&run));
    body.push_str(&sections::frames(&run));
    body.push_str(&sections::debris(&run));
    body.push_str(&sections::timeline(&run));
    document(&format!("{name} — breakup run report"), &body, None)
}

/// Writes `dir/report.html` (atomically) and returns its path.
pub fn write_run_report(dir: &Path) -> Result<PathBuf, IoError> {
    let path = dir.join("report.html");
    atomic::write_atomic(&path, render_run_report(dir).as_bytes())?;
    Ok(path)
}

/// How the run ended, as a coloured banner.
fn banner(run: &RunDir) -> String {
    let Some(_) = &run.summary else {
        let why = run.summary_problem.as_deref().unwrap_or("no summary.json");
        return format!(
            "<div class=\"banner warn\" id=\"status\">Unfinished run: {}. The run was killed, crashed or is still running; what follows is what its files hold so far.</div>\n",
            escape(why)
        );
    };
    let t = run
        .f64("end_time_s")
        .map_or("?".into(), |t| format!("{} s", num(t)));
    let step = run.get("steps").and_then(Value::as_u64).unwrap_or(0);
    if run.get("interrupted").and_then(Value::as_bool) == Some(true) {
        let ck = run.dir.join("checkpoint.h5");
        return format!(
            "<div class=\"banner warn\" id=\"status\">Interrupted (SIGINT or SIGTERM) at t = {t}, step {step}: this is a partial run. Continue it with <code>breakup run DECK --restart {}</code>.</div>\n",
            escape(&ck.display().to_string())
        );
    }
    if let Some(e) = run.get("error").and_then(Value::as_str) {
        return format!(
            "<div class=\"banner bad\" id=\"status\">Stopped by an error at t = {t}, step {step}: {}</div>\n",
            escape(e)
        );
    }
    format!("<div class=\"banner ok\" id=\"status\">Finished: t = {t} after {step} steps.</div>\n")
}

/// The summary figures and time-step limiters.
fn figures(run: &RunDir) -> String {
    if run.summary.is_none() {
        return String::new();
    }
    let n = |k: &str| run.f64(k).map_or("—".into(), num);
    let mut rows: Vec<(&str, String)> = vec![
        ("dimension", n("dimension")),
        ("particles (at the end)", n("particles")),
        ("steps", n("steps")),
        ("simulated time reached, s", n("end_time_s")),
        ("wall time, s", n("wall_s")),
        ("SPH particle-steps", n("sph_particle_steps")),
        ("particle-steps per wall second", n("particle_steps_per_s")),
        ("threads", n("threads")),
        ("snapshots", n("snapshots")),
        ("SPH energy error (E − E₀)/|E₀|", n("energy_rel_error")),
        (
            "SPH momentum error |P − P₀|, kg m/s",
            n("momentum_abs_error"),
        ),
    ];
    if let Some(r) = run.get("restarted_from").and_then(Value::as_str) {
        rows.push(("restarted from", r.to_string()));
    }
    let mut s = String::from("<h2>Summary</h2>\n<div class=\"grid\"><div>\n");
    s.push_str(&pairs(&rows));
    s.push_str("</div><div>\n");
    if let Some(Value::Object(counts)) = run.get("dt_limiter_counts") {
        let total: f64 = counts.values().filter_map(Value::as_f64).sum();
        let rows: Vec<Vec<String>> = counts
            .iter()
            .map(|(k, v)| {
                let c = v.as_f64().unwrap_or(0.0);
                vec![
                    format!("<span class=\"text\">{}</span>", escape(k)),
                    num(c),
                    format!("{:.1} %", 100.0 * c / total.max(1.0)),
                ]
            })
            .collect();
        s.push_str("<p>Steps limited by each criterion</p>\n");
        s.push_str(&table("limiters", &["criterion", "steps", "share"], &rows));
    }
    if let Some(m) = run.get("dt_min").filter(|m| !m.is_null()) {
        let _ = writeln!(
            s,
            "<p>Smallest particle-limited step: {} s by {} at particle {} ({}), t = {} s.</p>",
            m["dt_s"].as_f64().map_or("?".into(), num),
            escape(m["criterion"].as_str().unwrap_or("?")),
            m["particle"],
            escape(m["material"].as_str().unwrap_or("?")),
            m["time_s"].as_f64().map_or("?".into(), num)
        );
    }
    if let Some(Value::Object(stages)) = run.get("stage_wall_s") {
        let rows: Vec<Vec<String>> = stages
            .iter()
            .map(|(k, v)| vec![escape(k), v.as_f64().map_or("—".into(), num)])
            .collect();
        s.push_str("<p>Wall time by stage, s</p>\n");
        s.push_str(&table("stages", &["stage", "s"], &rows));
    }
    s.push_str("</div></div>\n");
    s
}

/// The deck's key parameters and the whole deck folded.
fn parameters(run: &RunDir) -> String {
    let Some(deck) = run.get("deck").and_then(Value::as_str) else {
        return String::new();
    };
    let mut s = String::from("<h2>Deck</h2>\n");
    let text = match std::fs::read_to_string(deck) {
        Ok(t) => t,
        Err(e) => {
            let _ = writeln!(
                s,
                "<p class=\"missing\">The deck {} cannot be read from here ({}).</p>",
                escape(deck),
                escape(&e.to_string())
            );
            return s;
        }
    };
    match text.parse::<toml::Table>() {
        Ok(t) => s.push_str(&deck_tables(&t)),
        Err(e) => {
            let _ = writeln!(
                s,
                "<p class=\"missing\">The deck is not valid TOML: {}</p>",
                escape(&e.to_string())
            );
        }
    }
    let _ = writeln!(
        s,
        "<details><summary>The whole deck ({})</summary><pre>{}</pre></details>",
        escape(deck),
        escape(&text)
    );
    s
}

/// `[simulation]`, `[sph]`, `[output]` key = value, the bodies as a table, which optional
/// tables are present.
fn deck_tables(t: &toml::Table) -> String {
    let mut s = String::from("<div class=\"grid\">\n");
    for section in ["simulation", "sph", "output"] {
        if let Some(toml::Value::Table(sec)) = t.get(section) {
            let rows: Vec<(&str, String)> =
                sec.iter().map(|(k, v)| (k.as_str(), inline(v))).collect();
            let _ = writeln!(s, "<div><p>[{section}]</p>{}</div>", pairs(&rows));
        }
    }
    s.push_str("</div>\n");
    if let Some(toml::Value::Array(bodies)) = t.get("bodies") {
        let cell = |b: &toml::Value, k: &str| b.get(k).map_or("—".into(), |v| escape(&inline(v)));
        let rows: Vec<Vec<String>> = bodies
            .iter()
            .map(|b| {
                let shape = b
                    .get("shape")
                    .and_then(|x| x.get("type"))
                    .map_or("—".into(), |v| escape(&inline(v)));
                vec![
                    cell(b, "name"),
                    cell(b, "material"),
                    shape,
                    cell(b, "spacing"),
                    cell(b, "velocity"),
                ]
            })
            .collect();
        s.push_str("<p>Bodies</p>\n");
        s.push_str(&table(
            "bodies",
            &["name", "material", "shape", "spacing", "velocity"],
            &rows,
        ));
    }
    let extra: Vec<&str> = ["materials", "satellite", "handover", "damage"]
        .into_iter()
        .filter(|k| t.contains_key(*k))
        .collect();
    if !extra.is_empty() {
        let _ = writeln!(
            s,
            "<p>Also set: {}.</p>",
            escape(
                &extra
                    .iter()
                    .map(|k| format!("[{k}]"))
                    .collect::<Vec<_>>()
                    .join(", ")
            )
        );
    }
    s
}

/// A TOML value on one line (strings without quotes).
fn inline(v: &toml::Value) -> String {
    match v {
        toml::Value::String(s) => s.clone(),
        other => other.to_string(),
    }
}
