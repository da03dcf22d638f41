//! Where a result came from, as reports record it: gtt's version and
//! commit, jsbsim's version, the host and the date.

/// Where a result came from: gtt's version and commit, jsbsim's version,
/// the host and the date (UTC).
pub fn provenance() -> Vec<(&'static str, String)> {
    let commit = std::process::Command::new("git")
        .arg("-C")
        .arg(gtt_sim::paths::project_dir())
        .args(["rev-parse", "--short=12", "HEAD"])
        .output()
        .ok()
        .filter(|o| o.status.success())
        .map(|o| String::from_utf8_lossy(&o.stdout).trim().to_owned())
        .filter(|c| !c.is_empty())
        .unwrap_or_else(|| "unknown (not a git checkout)".into());
    vec![
        (
            "gtt",
            format!("{} (commit {commit})", env!("CARGO_PKG_VERSION")),
        ),
        ("jsbsim", gtt_jsbsim::env::JSBSIM_VERSION.to_owned()),
        ("host", hostname()),
        (
            "date",
            chrono::DateTime::<chrono::Utc>::from(std::time::SystemTime::now())
                .format("%Y-%m-%d %H:%M:%S UTC")
                .to_string(),
        ),
    ]
}

/// This machine's name, for JUnit's `hostname`.
pub fn hostname() -> String {
    std::fs::read_to_string("/proc/sys/kernel/hostname")
        .ok()
        .or_else(|| std::env::var("HOSTNAME").ok())
        .map(|h| h.trim().to_owned())
        .filter(|h| !h.is_empty())
        .unwrap_or_else(|| "localhost".into())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_field_is_named_and_filled() {
        let p = provenance();
        let keys: Vec<&str> = p.iter().map(|(k, _)| *k).collect();
        assert_eq!(keys, ["gtt", "jsbsim", "host", "date"]);
        assert!(p.iter().all(|(_, v)| !v.is_empty()));
        assert!(!hostname().is_empty() && !hostname().contains('\n'));
    }
}
