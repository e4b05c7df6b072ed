//! The bench's record: where and when its numbers were measured. The record's files are
//! written by [`super::csv`] and [`super::markdown`].

/// Where and when: the date (UTC), the commit and the versions of the crates measured.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Provenance {
    /// YYYY-MM-DD, UTC.
    pub date: String,
    /// `git rev-parse HEAD` in the working directory, or "unknown".
    pub commit: String,
    /// (crate, version) of nhfork and the rapier it measures.
    pub versions: Vec<(&'static str, &'static str)>,
}

impl Provenance {
    /// Now, here.
    pub fn detect() -> Self {
        let secs = std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH)
            .map_or(0, |d| d.as_secs());
        let commit = std::process::Command::new("git")
            .args(["rev-parse", "HEAD"])
            .output()
            .ok()
            .filter(|o| o.status.success())
            .and_then(|o| String::from_utf8(o.stdout).ok())
            .map_or_else(|| "unknown".to_string(), |s| s.trim().to_string());
        Self {
            date: civil_date(secs / 86_400),
            commit,
            versions: vec![
                ("nhfork", env!("CARGO_PKG_VERSION")),
                ("rapier2d", rapier2d::VERSION),
                ("rapier2d-f64", rapier2d_f64::VERSION),
            ],
        }
    }
}

/// The date `days` after 1970-01-01 (Howard Hinnant's days-to-civil algorithm).
pub fn civil_date(days: u64) -> String {
    let z = days as i64 + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z.rem_euclid(146_097);
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let day = doy - (153 * mp + 2) / 5 + 1;
    let month = if mp < 10 { mp + 3 } else { mp - 9 };
    let year = yoe + era * 400 + i64::from(month <= 2);
    format!("{year:04}-{month:02}-{day:02}")
}
