//! The one rule for a cell of the CSV files the project writes: quoted
//! (RFC 4180) when it holds a comma, a quote or a line break.

/// `s` as a CSV cell.
///
/// ```
/// use nepso::experiment::csv_text::field;
/// assert_eq!(field("plain"), "plain");
/// assert_eq!(field("a,b"), "\"a,b\"");
/// assert_eq!(field("a \"b\""), "\"a \"\"b\"\"\"");
/// ```
pub fn field(s: &str) -> String {
    if s.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}
