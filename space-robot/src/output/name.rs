//! The one way a name of the user's (a stage's) or of a model (its id) becomes part of a
//! file or folder name.

/// Most bytes of a name part: with a model's id and a suffix it stays under the 255 bytes a
/// file name may have.
const MAX_BYTES: usize = 100;

/// `name` as part of a file name: every character other than a letter, a digit, `-` and
/// `_` becomes `_`, so it can never climb out of its folder (`../x`), hide (`.x`), name a
/// folder (`a/b`) or be empty; cut to 100 bytes on a character boundary. Scenario
/// validation refuses two stages whose names give one part.
///
/// ```
/// use space_robot::file_name_part;
/// assert_eq!(file_name_part("../../esc"), "______esc");
/// assert_eq!(file_name_part("x.y/z"), "x_y_z");
/// assert_eq!(file_name_part(""), "_");
/// assert_eq!(file_name_part("Étape-1_b"), "Étape-1_b");
/// ```
pub fn file_name_part(name: &str) -> String {
    let mut out = String::with_capacity(name.len().min(MAX_BYTES));
    for c in name.chars().map(|c| if c.is_alphanumeric() || c == '-' || c == '_' { c } else { '_' }) {
        if out.len() + c.len_utf8() > MAX_BYTES {
            break;
        }
        out.push(c);
    }
    if out.is_empty() {
        out.push('_');
    }
    out
}
