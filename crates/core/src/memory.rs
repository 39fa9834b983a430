//! The memory budget of a render: sizes in bytes written and read as users
//! write them (`512MiB`, `8GB`, `2G`, a plain number of bytes), and the
//! default limit — half the machine's physical memory, or of the control
//! group's limit when that is smaller.

/// Bytes in a GiB.
const GIB: u64 = 1 << 30;

/// The default budget: half of physical memory (or of the cgroup's limit,
/// if lower); 8 GiB where neither can be read.
/// Read once per process.
#[must_use]
pub fn default_limit() -> u64 {
    static LIMIT: std::sync::OnceLock<u64> = std::sync::OnceLock::new();
    *LIMIT.get_or_init(|| physical_memory().map_or(8 * GIB, |m| m / 2))
}

#[cfg(target_os = "linux")]
fn physical_memory() -> Option<u64> {
    // SAFETY: sysconf has no preconditions.
    let (pages, size) = unsafe {
        (
            libc::sysconf(libc::_SC_PHYS_PAGES),
            libc::sysconf(libc::_SC_PAGESIZE),
        )
    };
    let physical = u64::try_from(pages)
        .ok()?
        .checked_mul(u64::try_from(size).ok()?)?;
    let cgroup = std::fs::read_to_string("/sys/fs/cgroup/memory.max")
        .ok()
        .and_then(|s| s.trim().parse::<u64>().ok());
    Some(cgroup.map_or(physical, |c| c.min(physical)))
}

#[cfg(not(target_os = "linux"))]
fn physical_memory() -> Option<u64> {
    None
}

/// `bytes` for people: `812 B`, `3.4 MB`, `37.6 GB` (decimal units, one
/// decimal).
#[must_use]
pub fn format_bytes(bytes: u64) -> String {
    const UNITS: [&str; 6] = ["B", "kB", "MB", "GB", "TB", "PB"];
    let mut value = bytes as f64;
    let mut unit = 0;
    while value >= 1000.0 && unit + 1 < UNITS.len() {
        value /= 1000.0;
        unit += 1;
    }
    if unit == 0 {
        format!("{bytes} B")
    } else {
        format!("{value:.1} {}", UNITS[unit])
    }
}

/// Parses a size: a whole number of bytes, optionally followed by a unit
/// `k`/`M`/`G`/`T` (powers of 1000, also spelled `kB`, `MB`, …) or
/// `KiB`/`MiB`/`GiB`/`TiB` (powers of 1024); a fractional number needs a
/// unit (`1.5GiB`). At least 1 MiB, so that a typo does not refuse
/// everything.
///
/// # Errors
/// Anything else, in words for the user.
pub fn parse_size(text: &str) -> Result<u64, String> {
    let t = text.trim();
    let split = t
        .find(|c: char| !(c.is_ascii_digit() || c == '.'))
        .unwrap_or(t.len());
    let (number, unit) = (&t[..split], t[split..].trim());
    let scale: u64 = match unit.to_ascii_lowercase().as_str() {
        "" | "b" => 1,
        "k" | "kb" => 1000,
        "m" | "mb" => 1000_u64.pow(2),
        "g" | "gb" => 1000_u64.pow(3),
        "t" | "tb" => 1000_u64.pow(4),
        "kib" => 1 << 10,
        "mib" => 1 << 20,
        "gib" => 1 << 30,
        "tib" => 1 << 40,
        _ => {
            return Err(format!(
                "\"{text}\": unknown unit \"{unit}\"; use e.g. 512MiB, 8GB or a number of bytes"
            ));
        }
    };
    let value: f64 = number
        .parse()
        .map_err(|_| format!("\"{text}\": expected a size such as 512MiB, 8GB or 1073741824"))?;
    let bytes = value * scale as f64;
    if !(bytes.is_finite() && bytes >= (1 << 20) as f64 && bytes <= 1e18) {
        return Err(format!(
            "\"{text}\": a memory limit must be from 1 MiB to 1 EB"
        ));
    }
    Ok(bytes as u64)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sizes_parse_in_both_unit_systems() {
        assert_eq!(parse_size("512MiB"), Ok(512 << 20));
        assert_eq!(parse_size("8GB"), Ok(8_000_000_000));
        assert_eq!(parse_size("2g"), Ok(2_000_000_000));
        assert_eq!(parse_size("1.5GiB"), Ok(3 << 29));
        assert_eq!(parse_size(" 1073741824 "), Ok(1 << 30));
        for bad in [
            "",
            "GB",
            "12 furlongs",
            "-1GB",
            "1e3",
            "100",
            "1..2G",
            "1e30",
        ] {
            assert!(parse_size(bad).is_err(), "{bad:?} was accepted");
        }
    }

    #[test]
    fn bytes_format_with_their_unit() {
        assert_eq!(format_bytes(812), "812 B");
        assert_eq!(format_bytes(3_400_000), "3.4 MB");
        assert_eq!(format_bytes(37_580_963_840), "37.6 GB");
    }

    #[test]
    fn the_default_is_half_of_something_real() {
        let limit = default_limit();
        assert!(limit >= 64 << 20, "{limit}");
    }
}
