//! The validation report in two forms from one table: `report.md` and `report.html` (one page,
//! no server, no script: the table first, then each scenario's checks, video and plots; laid
//! out for a laptop and a phone).

use crate::realism_study::{Band, case_names};
use crate::runner::Summary;
use crate::validate::{CheckKind, Report, Row, VARIANTS, Video};
use controller::Choice;
use std::fmt::Write;

/// How a cell reads: plain, or a check passed / failed (bold in Markdown, coloured in HTML).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Mark {
    Plain,
    Pass,
    Fail,
}

/// One cell of the summary table.
#[derive(Clone, Debug)]
pub struct Cell {
    pub text: String,
    pub mark: Mark,
}

fn plain(text: impl Into<String>) -> Cell {
    Cell {
        text: text.into(),
        mark: Mark::Plain,
    }
}

fn marked(text: impl Into<String>, passed: bool) -> Cell {
    Cell {
        text: text.into(),
        mark: if passed { Mark::Pass } else { Mark::Fail },
    }
}

/// The summary table: its header and one row of cells per scenario (the first cell is the
/// scenario's name).
pub struct Grid {
    pub header: Vec<String>,
    pub rows: Vec<Vec<Cell>>,
}

/// A compared run's cell: its mean load error, or when it diverged.
fn compared(c: Option<&Summary>) -> Cell {
    match c {
        Some(c) if c.diverged => marked(
            format!("diverged at {:.1} s", c.diverged_at_s.unwrap_or(f64::NAN)),
            false,
        ),
        Some(c) => plain(format!("{:.2} cm", c.mean_load_error_m * 100.0)),
        None => plain("–"),
    }
}

/// The summary table of a report: one row per scenario, a column per baseline and per
/// [`VARIANTS`] entry where the report has them (`--compare`).
pub fn grid(r: &Report) -> Grid {
    let kinds: Vec<_> = r
        .rows
        .first()
        .map(|row| row.compare.iter().map(|c| c.0).collect())
        .unwrap_or_default();
    let n_variants = if r.rows.iter().any(|row| !row.variants.is_empty()) {
        VARIANTS.len()
    } else {
        0
    };
    let mut header: Vec<String> = [
        "scenario",
        "plant",
        "controller",
        "paper",
        "ours",
        "at or under",
        "other checks",
        "diverged",
    ]
    .map(String::from)
    .to_vec();
    header.extend(kinds.iter().map(|k| k.name().to_string()));
    header.extend(VARIANTS.iter().take(n_variants).map(|v| v.0.to_string()));
    let rows = r
        .rows
        .iter()
        .map(|row| {
            let s = &row.summary;
            let (paper, ours, under) = match &row.scenario.paper {
                Some(p) => {
                    let v = crate::validate::metric(s, &p.metric).unwrap_or(f64::NAN);
                    (
                        plain(format!("{:.2} cm ({})", p.value * 100.0, p.source)),
                        plain(format!("{:.2} cm", v * 100.0)),
                        marked(if v <= p.value { "yes" } else { "no" }, v <= p.value),
                    )
                }
                None => (
                    plain("–"),
                    plain(format!("{:.2} cm", s.mean_load_error_m * 100.0)),
                    plain("–"),
                ),
            };
            let others: Vec<_> = row
                .checks
                .iter()
                .filter(|c| c.kind != CheckKind::Paper)
                .collect();
            let passed = others.iter().filter(|c| c.passed).count();
            let other = if others.is_empty() {
                plain("–")
            } else {
                marked(
                    format!("{passed}/{} passed", others.len()),
                    passed == others.len(),
                )
            };
            let mut cells = vec![
                plain(&s.scenario),
                plain(&s.plant),
                plain(&s.controller),
                paper,
                ours,
                under,
                other,
                marked(if s.diverged { "yes" } else { "no" }, !s.diverged),
            ];
            for k in &kinds {
                cells.push(compared(
                    row.compare.iter().find(|c| c.0 == *k).map(|c| &c.1),
                ));
            }
            for i in 0..n_variants {
                cells.push(compared(
                    row.variants.iter().find(|v| v.0 == i).map(|v| &v.1),
                ));
            }
            cells
        })
        .collect();
    Grid { header, rows }
}

/// The summary table in Markdown, as `qsls validate` prints it (failed checks in bold).
pub fn table(r: &Report) -> String {
    let g = grid(r);
    let mut t = format!("| {} |\n|", g.header.join(" | "));
    t += &"---|".repeat(g.header.len());
    t += "\n";
    for row in &g.rows {
        t += "|";
        for c in row {
            match c.mark {
                Mark::Fail => {
                    let _ = write!(t, " **{}** |", c.text);
                }
                _ => {
                    let _ = write!(t, " {} |", c.text);
                }
            }
        }
        t += "\n";
    }
    t
}

/// The cross-check rows: scenario, MuJoCo's and the rigid plant's mean load error (m).
fn cross_rows(r: &Report) -> Vec<(&str, f64, f64)> {
    r.rows
        .iter()
        .filter_map(|row| {
            let c = row.cross.as_ref()?;
            Some((
                row.summary.scenario.as_str(),
                row.summary.mean_load_error_m,
                c.mean_load_error_m,
            ))
        })
        .collect()
}

/// The one-line summary of a run under its heading.
fn run_line(s: &Summary) -> String {
    format!(
        "mean / rms / max load error {:.2} / {:.2} / {:.2} cm, mean quadrotor error {:.2} cm, min tension {:.3} N, max cable angle {:.1} deg, max P {:.4}.",
        s.mean_load_error_m * 100.0,
        s.rms_load_error_m * 100.0,
        s.max_load_error_m * 100.0,
        s.mean_quad_error_m * 100.0,
        s.min_tension_n,
        s.max_cable_angle_deg,
        s.max_feasibility_p
    )
}

const INTRO: &str = "Generated by `qsls validate`. \"ours\" is the steady-state mean load position error over each scenario's window (`mean_load_error_m`).";

/// `report.md`.
pub fn markdown(r: &Report) -> String {
    let mut m = format!("# qsls validation report\n\n{INTRO}\n\n");
    m += &table(r);
    m += "\n## Cross-check: the same scenario on the rigid analytic plant\n\n| scenario | MuJoCo | rigid | difference |\n|---|---|---|---|\n";
    for (name, a, b) in cross_rows(r) {
        let _ = writeln!(
            m,
            "| {name} | {:.3} mm | {:.3} mm | {:.1} % |",
            a * 1e3,
            b * 1e3,
            (a - b).abs() / b * 100.0
        );
    }
    m += "\n## Checks\n\n";
    for row in &r.rows {
        for c in &row.checks {
            let _ = writeln!(
                m,
                "- {} — {}: **{}** ({})",
                row.summary.scenario,
                c.name,
                if c.passed { "pass" } else { "FAIL" },
                c.detail
            );
        }
    }
    m += "\n## Runs\n\n";
    for row in &r.rows {
        let name = &row.summary.scenario;
        let _ = writeln!(m, "### {name}\n\n{}\n", row.scenario.description);
        let _ = writeln!(m, "{}\n", run_line(&row.summary));
        if let Video::Written(v) = &row.video {
            let _ = writeln!(m, "Video: [{name}/{v}]({name}/{v})\n");
        }
        for p in &row.plots {
            let _ = writeln!(m, "![{name} {p}]({name}/{p})");
        }
        m += "\n";
    }
    if !r.realism.is_empty() {
        m += "## Realism: the experiments as a lab sees them\n\n";
        m += &realism_tables(r);
        for row in &r.realism {
            let name = &row.scenario.name;
            let _ = writeln!(m, "![{name} realism]({name}/{})", row.chart);
        }
    }
    m
}

/// Where the paper's figure falls against a band.
fn band_verdict(paper: f64, b: &Band) -> &'static str {
    if b.p5.is_nan() {
        "no band (no run flew)"
    } else if paper < b.p5 {
        "below the band"
    } else if paper > b.p95 {
        "above the band"
    } else {
        "inside"
    }
}

/// The realism study's tables in Markdown (printed by `qsls validate --realism-study` after the
/// ideal table, and in `report.md`): what each imperfection adds, the predicted band beside the
/// paper's figure, and the checks under the whole lab profile.
pub fn realism_tables(r: &Report) -> String {
    let mut m = String::new();
    if r.realism.is_empty() {
        return m;
    }
    let names = case_names();
    m += "What each imperfection costs: the scenario's metric (mean load error) with the ideal loop, then what each effect alone at its lab value adds, then all of them (docs/realism.md).\n\n| scenario |";
    for n in &names {
        let _ = write!(m, " {n} |");
    }
    m += "\n|---|";
    m += &"---|".repeat(names.len());
    m += "\n";
    for row in &r.realism {
        let _ = write!(m, "| {} |", row.scenario.name);
        let ideal = row.cases.first().map(|(_, s)| row.value(s));
        for (i, (_, s)) in row.cases.iter().enumerate() {
            let v = row.value(s);
            let text = if s.diverged {
                format!("diverged at {:.1} s", s.diverged_at_s.unwrap_or(f64::NAN))
            } else if i == 0 || i + 1 == row.cases.len() {
                format!("{:.2} mm", v * 1e3)
            } else {
                format!("{:+.2} mm", (v - ideal.unwrap_or(f64::NAN)) * 1e3)
            };
            let _ = write!(m, " {text} |");
        }
        m += "\n";
    }
    if let Some(runs) = r
        .realism
        .iter()
        .find_map(|row| row.band.as_ref().map(|b| b.runs))
    {
        let _ = write!(
            m,
            "\nThe predicted band: {runs} runs per experiment, each drawing every lab parameter from its range and new noise seeds; p5 / median / p95 of the metric over the runs that flew.\n\n| scenario | paper | ideal | p5 | median | p95 | failed | the paper's figure |\n|---|---|---|---|---|---|---|---|\n"
        );
        for row in &r.realism {
            let Some(b) = &row.band else { continue };
            let ideal = row.cases.first().map_or(f64::NAN, |(_, s)| row.value(s));
            let (paper, verdict) = match &row.scenario.paper {
                Some(p) => {
                    let mut paper = format!("{:.2} cm ({})", p.value * 100.0, p.source);
                    let mut verdict = band_verdict(p.value, b).to_string();
                    for o in &p.others {
                        let _ = write!(paper, "; {} {:.2} cm", o.source, o.value * 100.0);
                        let _ = write!(verdict, "; {} {}", o.source, band_verdict(o.value, b));
                    }
                    (paper, verdict)
                }
                None => ("–".into(), "–".into()),
            };
            let _ = writeln!(
                m,
                "| {} | {paper} | {:.2} cm | {:.2} cm | {:.2} cm | {:.2} cm | {} of {} | {verdict} |",
                row.scenario.name,
                ideal * 100.0,
                b.p5 * 100.0,
                b.median * 100.0,
                b.p95 * 100.0,
                b.failures,
                b.runs
            );
        }
    }
    if let Some(first) = r.realism.iter().find(|row| !row.failure_split.is_empty()) {
        m += "\nWhich parameter the failures follow: the share of the Monte-Carlo's runs that diverged among the draws in the upper half of each parameter's range / in the lower half (`DIR/NAME/realism-draws.json` has every draw).\n\n| parameter |";
        for row in &r.realism {
            let _ = write!(m, " {} |", row.scenario.name);
        }
        m += "\n|---|";
        m += &"---|".repeat(r.realism.len());
        m += "\n";
        for (i, (name, _, _)) in first.failure_split.iter().enumerate() {
            let _ = write!(m, "| {name} |");
            for row in &r.realism {
                match row.failure_split.get(i) {
                    Some((_, up, down)) => {
                        let _ = write!(m, " {:.0} % / {:.0} % |", up * 100.0, down * 100.0);
                    }
                    None => m += " – |",
                }
            }
            m += "\n";
        }
    }
    let checks: Vec<_> = r
        .realism
        .iter()
        .flat_map(|row| row.lab_checks.iter().map(move |c| (&row.scenario.name, c)))
        .collect();
    if !checks.is_empty() {
        m += "\nThe checks flown with the whole lab profile:\n\n";
        for (name, c) in checks {
            let _ = writeln!(
                m,
                "- {name} — {}: **{}** ({})",
                c.name,
                if c.passed { "pass" } else { "FAIL" },
                c.detail
            );
        }
    }
    m
}

/// Text for HTML: `&`, `<`, `>` and `"` escaped.
fn esc(s: &str) -> String {
    let mut o = String::with_capacity(s.len());
    for ch in s.chars() {
        match ch {
            '&' => o += "&amp;",
            '<' => o += "&lt;",
            '>' => o += "&gt;",
            '"' => o += "&quot;",
            c => o.push(c),
        }
    }
    o
}

/// Markdown's `code` spans as `<code>`, the rest escaped.
fn esc_code(s: &str) -> String {
    s.split('`')
        .enumerate()
        .map(|(i, part)| {
            if i % 2 == 1 {
                format!("<code>{}</code>", esc(part))
            } else {
                esc(part)
            }
        })
        .collect()
}

/// A scenario's anchor in the page.
fn anchor(name: &str) -> String {
    format!(
        "run-{}",
        name.replace(|c: char| !c.is_ascii_alphanumeric(), "-")
    )
}

const STYLE: &str = r#"
:root { --ink: #1b1f24; --muted: #57606a; --line: #d0d7de; --head: #24476b; --pass: #1a7f37; --fail: #cf222e; }
* { box-sizing: border-box; }
body { margin: 0; font: 15px/1.5 system-ui, -apple-system, "Segoe UI", sans-serif; color: var(--ink); background: #fff; }
main { max-width: 1200px; margin: 0 auto; padding: 16px; }
h1 { font-size: 1.6em; margin: 0.2em 0 0.4em; }
h2 { font-size: 1.3em; margin: 1.6em 0 0.4em; border-bottom: 1px solid var(--line); }
p.note, p.line { color: var(--muted); }
.scroll { overflow-x: auto; -webkit-overflow-scrolling: touch; border: 1px solid var(--line); border-radius: 6px; }
table { border-collapse: collapse; width: 100%; font-variant-numeric: tabular-nums; }
th, td { padding: 6px 9px; border-bottom: 1px solid var(--line); text-align: left; white-space: nowrap; }
thead th { background: var(--head); color: #fff; position: sticky; top: 0; }
tbody tr { background: #fff; }
tbody tr:nth-child(even) { background: #f6f8fa; }
th:first-child, td:first-child { position: sticky; left: 0; z-index: 1; }
tbody td:first-child { background: inherit; box-shadow: 1px 0 0 var(--line); }
thead th:first-child { z-index: 2; }
td.pass { color: var(--pass); font-weight: 600; }
td.fail { color: var(--fail); font-weight: 700; }
.badge { display: inline-block; min-width: 3.2em; text-align: center; padding: 0 6px; border-radius: 10px; color: #fff; font-size: 0.85em; font-weight: 600; }
.badge.pass { background: var(--pass); }
.badge.fail { background: var(--fail); }
ul.checks { padding-left: 0; list-style: none; }
ul.checks li { margin: 4px 0; }
nav { display: flex; flex-wrap: wrap; gap: 6px; margin: 8px 0 0; }
nav a { padding: 2px 8px; border: 1px solid var(--line); border-radius: 12px; text-decoration: none; color: var(--head); font-size: 0.9em; }
video { width: 100%; max-width: 720px; display: block; background: #000; border-radius: 6px; }
.plots { display: grid; grid-template-columns: repeat(auto-fill, minmax(340px, 1fr)); gap: 10px; margin-top: 10px; }
.plots img { width: 100%; height: auto; border: 1px solid var(--line); border-radius: 4px; }
@media (max-width: 600px) { main { padding: 10px; } body { font-size: 14px; } .plots { grid-template-columns: 1fr; } }
"#;

/// `report.html`: the table first, then the cross-check, then a section per scenario with its
/// checks (pass/fail), its video and its plots. Paths are relative to the report's folder.
pub fn html(r: &Report) -> String {
    let mut h =
        String::from("<!doctype html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n");
    h += "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n";
    h += "<title>qsls validation report</title>\n<style>";
    h += STYLE;
    h += "</style>\n</head>\n<body>\n<main>\n<h1>qsls validation report</h1>\n";
    let _ = writeln!(h, "<p class=\"note\">{}</p>", esc_code(INTRO));
    let passed: usize = r
        .rows
        .iter()
        .map(|row| row.checks.iter().filter(|c| c.passed).count())
        .sum();
    let checks: usize = r.rows.iter().map(|row| row.checks.len()).sum();
    let _ = writeln!(
        h,
        "<p>{} scenarios, {passed} of {checks} checks passed, {} diverged.</p>",
        r.rows.len(),
        r.rows.iter().filter(|row| row.summary.diverged).count()
    );
    // the table
    let g = grid(r);
    h += "<div class=\"scroll\">\n<table id=\"validation\">\n<thead><tr>";
    for c in &g.header {
        let _ = write!(h, "<th>{}</th>", esc(c));
    }
    h += "</tr></thead>\n<tbody>\n";
    for row in &g.rows {
        h += "<tr>";
        for (i, c) in row.iter().enumerate() {
            let class = match c.mark {
                Mark::Plain => "",
                Mark::Pass => " class=\"pass\"",
                Mark::Fail => " class=\"fail\"",
            };
            if i == 0 {
                let _ = write!(
                    h,
                    "<td><a href=\"#{}\">{}</a></td>",
                    anchor(&c.text),
                    esc(&c.text)
                );
            } else {
                let _ = write!(h, "<td{class}>{}</td>", esc(&c.text));
            }
        }
        h += "</tr>\n";
    }
    h += "</tbody>\n</table>\n</div>\n";
    // the cross-check
    let cross = cross_rows(r);
    if !cross.is_empty() {
        h += "<h2 id=\"cross-check\">Cross-check: the same scenario on the rigid analytic plant</h2>\n";
        h += "<div class=\"scroll\"><table><thead><tr><th>scenario</th><th>MuJoCo</th><th>rigid</th><th>difference</th></tr></thead><tbody>\n";
        for (name, a, b) in cross {
            let _ = writeln!(
                h,
                "<tr><td>{}</td><td>{:.3} mm</td><td>{:.3} mm</td><td>{:.1} %</td></tr>",
                esc(name),
                a * 1e3,
                b * 1e3,
                (a - b).abs() / b * 100.0
            );
        }
        h += "</tbody></table></div>\n";
    }
    // the runs
    h += "<h2 id=\"runs\">Runs</h2>\n<nav>";
    for row in &r.rows {
        let name = &row.summary.scenario;
        let _ = write!(h, "<a href=\"#{}\">{}</a>", anchor(name), esc(name));
    }
    h += "</nav>\n";
    for row in &r.rows {
        section(&mut h, row);
    }
    if !r.realism.is_empty() {
        realism_section(&mut h, r);
    }
    h += "</main>\n</body>\n</html>\n";
    h
}

/// The realism study in `report.html`: its tables (from the Markdown ones' data) and charts.
fn realism_section(h: &mut String, r: &Report) {
    *h += "<section id=\"realism\">\n<h2>Realism: the experiments as a lab sees them</h2>\n";
    // the Markdown tables, converted line by line (cells are plain text)
    let mut in_table = false;
    for line in realism_tables(r).lines() {
        if line.starts_with("|---") {
            continue;
        }
        if let Some(cells) = line.strip_prefix('|') {
            let cells: Vec<&str> = cells.trim_end_matches('|').split(" | ").collect();
            if !in_table {
                *h += "<div class=\"scroll\"><table><thead><tr>";
                for c in &cells {
                    let _ = write!(h, "<th>{}</th>", esc(c.trim()));
                }
                *h += "</tr></thead><tbody>\n";
                in_table = true;
                continue;
            }
            *h += "<tr>";
            for c in &cells {
                let c = c.trim();
                let class = match c {
                    "inside" => " class=\"pass\"",
                    "above the band" | "below the band" => " class=\"fail\"",
                    _ if c.starts_with("diverged") => " class=\"fail\"",
                    _ => "",
                };
                let _ = write!(h, "<td{class}>{}</td>", esc(c));
            }
            *h += "</tr>\n";
            continue;
        }
        if in_table {
            *h += "</tbody></table></div>\n";
            in_table = false;
        }
        if let Some(item) = line.strip_prefix("- ") {
            let passed = item.contains("**pass**");
            let text = item.replace("**pass**", "").replace("**FAIL**", "");
            let (class, word) = if passed {
                ("pass", "pass")
            } else {
                ("fail", "FAIL")
            };
            let _ = writeln!(
                h,
                "<p><span class=\"badge {class}\">{word}</span> {}</p>",
                esc(&text)
            );
        } else if !line.trim().is_empty() {
            let _ = writeln!(h, "<p>{}</p>", esc_code(line));
        }
    }
    if in_table {
        *h += "</tbody></table></div>\n";
    }
    *h += "<div class=\"plots\">\n";
    for row in &r.realism {
        let name = &row.scenario.name;
        let _ = writeln!(
            h,
            "<img src=\"{0}/{1}\" alt=\"{0} realism\">",
            esc(name),
            esc(&row.chart)
        );
    }
    *h += "</div>\n</section>\n";
}

/// One scenario's section of `report.html`.
fn section(h: &mut String, row: &Row) {
    let name = &row.summary.scenario;
    let _ = writeln!(
        h,
        "<section id=\"{}\">\n<h2>{}</h2>\n<p>{}</p>\n<p class=\"line\">{}</p>",
        anchor(name),
        esc(name),
        esc_code(&row.scenario.description),
        esc(&run_line(&row.summary))
    );
    if !row.checks.is_empty() {
        *h += "<ul class=\"checks\">\n";
        for c in &row.checks {
            let (class, word) = if c.passed {
                ("pass", "pass")
            } else {
                ("fail", "FAIL")
            };
            let _ = writeln!(
                h,
                "<li><span class=\"badge {class}\">{word}</span> {} <span class=\"note\">({})</span></li>",
                esc(&c.name),
                esc(&c.detail)
            );
        }
        *h += "</ul>\n";
    }
    match &row.video {
        Video::Written(v) => {
            let _ = writeln!(
                h,
                "<video controls muted loop playsinline preload=\"metadata\" src=\"{}/{}\"></video>",
                esc(name),
                esc(v)
            );
        }
        Video::Failed(why) => {
            let _ = writeln!(h, "<p class=\"note\">No video: {}</p>", esc(why));
        }
        Video::NotAsked => {}
    }
    *h += "<div class=\"plots\">\n";
    for p in &row.plots {
        let _ = writeln!(
            h,
            "<img src=\"{0}/{1}\" alt=\"{0} {1}\">",
            esc(name),
            esc(p)
        );
    }
    *h += "</div>\n</section>\n";
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn html_text_is_escaped_and_code_spans_become_code() {
        assert_eq!(esc("a<b & \"c\">"), "a&lt;b &amp; &quot;c&quot;&gt;");
        assert_eq!(esc_code("x `k<1` y"), "x <code>k&lt;1</code> y");
        assert_eq!(anchor("exp-lissajous-0.5"), "run-exp-lissajous-0-5");
    }
}
