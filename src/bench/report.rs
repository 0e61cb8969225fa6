//! The report's text forms: the table printed and written as `table.txt`,
//! and `bench.csv`. (`bench.json` is the report serialized as it is.)

use super::BenchReport;

/// The table, one line per configuration.
#[must_use]
pub fn table(report: &BenchReport) -> String {
    let mut text = format!(
        "{:<58} {:>9} {:>9} {:>14} {:>7} {:>7} {:>6} {:>7} {:>6} {:>8}\n",
        "configuration",
        "startup",
        "median",
        "range ms",
        "×floor",
        "max",
        "p99",
        ">1 code",
        "rmse",
        "frontier"
    );
    for m in &report.measurements {
        text.push_str(&format!(
            "{:<58} {:>7.1}ms {:>7.2}ms {:>6.2}..{:<6.2} {:>7.2} {:>7.2} {:>6.2} {:>6.2}% {:>6.3} {:>8}\n",
            m.label,
            m.startup_ms,
            m.median_ms,
            m.min_ms,
            m.max_ms,
            m.floor_ratio,
            m.error.max,
            m.error.p99,
            m.error.over_one * 100.0,
            m.error.rmse,
            if m.frontier { "*" } else { "" }
        ));
    }
    for c in &report.comparisons {
        text.push_str(&format!(
            "{}: {} {:.2} ms against {} {:.2} ms, side by side: {:.3}×; images differ by at most {} code(s) ({} pixels)\n",
            c.what, c.a, c.a_ms, c.b, c.b_ms, c.ratio, c.max_code_difference, c.pixels_differing
        ));
    }
    for b in &report.batch {
        text.push_str(&format!(
            "batch of {} frames at {}², PNG compression {}: plain loop {:.2} s, overlapped {:.2} s: {:.2}× the throughput (rendering alone {:.2} s, the plain loop's CPU {:.2} s on {} cores: a ceiling of about {:.2}×; {:.0}% of it, round by round)\n",
            b.frames, b.size, b.compression, b.plain_s, b.overlapped_s, b.speedup, b.render_only_s, b.plain_cpu_s, b.cores, b.ceiling, 100.0 * b.ceiling_share
        ));
    }
    text.push_str("targets:\n");
    for t in &report.targets {
        text.push_str(&format!(
            "  [{}] {}: {}\n",
            if t.met { "met" } else { "NOT met" },
            t.target,
            t.measured
        ));
    }
    text
}

/// The CSV file: one row per configuration.
#[must_use]
pub fn csv(report: &BenchReport) -> String {
    let mut text = String::from(
        "label,shape,program,shading,stacks,slices,msaa,mode,transfer,cull,size,startup_ms,median_ms,min_ms,max_ms,floor_ms,floor_ratio,pixels,max_codes,p99_codes,over_one_share,rmse_codes,frontier\n",
    );
    for m in &report.measurements {
        let c = &m.config;
        text.push_str(&format!(
            "{},{:?},{:?},{:?},{},{},{},{:?},{:?},{},{},{:.3},{:.4},{:.4},{:.4},{:.4},{:.4},{},{:.4},{:.4},{:.6},{:.5},{}\n",
            m.label,
            c.shape,
            c.program,
            c.shading,
            c.tessellation.0,
            c.tessellation.1,
            c.msaa,
            c.mode,
            c.transfer,
            c.cull,
            c.size,
            m.startup_ms,
            m.median_ms,
            m.min_ms,
            m.max_ms,
            m.floor_ms,
            m.floor_ratio,
            m.error.pixels,
            m.error.max,
            m.error.p99,
            m.error.over_one,
            m.error.rmse,
            m.frontier
        ));
    }
    text
}
