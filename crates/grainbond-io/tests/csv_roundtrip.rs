//! Pins the CSV output: the header line holds the column names, every f64 written by
//! `SeriesTable` parses back bitwise equal (including extremes, subnormals and -0), fields
//! needing it are quoted, the mixed-type log writes integers, floats and text as given and
//! rejects rows of the wrong length.

use grainbond_io::{CsvValue, IoError, SeriesTable, write_csv};

/// Splits one line of the crate's CSV output (quoted fields may contain commas and quotes).
fn split_fields(line: &str) -> Vec<String> {
    let mut fields = Vec::new();
    let mut field = String::new();
    let mut quoted = false;
    let mut chars = line.chars().peekable();
    while let Some(c) = chars.next() {
        match (c, quoted) {
            ('"', true) if chars.peek() == Some(&'"') => {
                field.push('"');
                chars.next();
            }
            ('"', _) => quoted = !quoted,
            (',', false) => fields.push(std::mem::take(&mut field)),
            (other, _) => field.push(other),
        }
    }
    fields.push(field);
    fields
}

#[test]
fn series_values_round_trip_bitwise() {
    let columns = ["time_s", "force, N", "energy \"J\""];
    let mut table = SeriesTable::new(columns);
    let mut state = 0x2545_f491_4f6c_dd1d_u64;
    let mut expected = Vec::new();
    let specials = [
        [0.0, -0.0, 1.0],
        [f64::MAX, f64::MIN, f64::MIN_POSITIVE],
        [5e-324, -1e-310, 1.0 / 3.0],
        [0.1 + 0.2, 1e15, 9.999_999_999_999_999e14],
        [1e-4, 9.999e-5, -123_456_789.987_654_3],
    ];
    for row in specials {
        table.push_row(&row).unwrap();
        expected.push(row);
    }
    // Pseudo-random bit patterns covering all exponents (finite ones only).
    while expected.len() < 2000 {
        let mut row = [0.0; 3];
        for value in &mut row {
            loop {
                state ^= state << 13;
                state ^= state >> 7;
                state ^= state << 17;
                let candidate = f64::from_bits(state);
                if candidate.is_finite() {
                    *value = candidate;
                    break;
                }
            }
        }
        table.push_row(&row).unwrap();
        expected.push(row);
    }

    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("series.csv");
    table.write(&path).unwrap();
    let text = std::fs::read_to_string(&path).unwrap();
    let mut lines = text.lines();
    assert_eq!(split_fields(lines.next().unwrap()), columns);
    let mut count = 0;
    for (line, row) in lines.zip(&expected) {
        let fields = split_fields(line);
        assert_eq!(fields.len(), 3, "{line}");
        for (field, value) in fields.iter().zip(row) {
            let back: f64 = field.parse().unwrap();
            assert_eq!(back.to_bits(), value.to_bits(), "{field} vs {value:e}");
        }
        count += 1;
    }
    assert_eq!(count, expected.len());
    assert!(text.ends_with('\n'));
    assert_eq!(table.len(), expected.len());
    assert_eq!(table.row(1), Some(&specials[1][..]));
}

#[test]
fn mixed_log_writes_values_as_given() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("broken_bonds.csv");
    let rows = vec![
        vec![
            CsvValue::from(120_000_u64),
            CsvValue::from(-3_i32),
            CsvValue::from(1.0 / 3.0),
            CsvValue::from("tension, then shear"),
        ],
        vec![
            CsvValue::from(usize::MAX),
            CsvValue::from(i64::MIN),
            CsvValue::from(-0.0),
            CsvValue::from(String::from("say \"shear\"")),
        ],
    ];
    write_csv(&path, &["step", "delta", "g", "mode"], &rows).unwrap();
    let text = std::fs::read_to_string(&path).unwrap();
    let lines: Vec<Vec<String>> = text.lines().map(split_fields).collect();
    assert_eq!(lines[0], ["step", "delta", "g", "mode"]);
    assert_eq!(lines[1][0], "120000");
    assert_eq!(lines[1][1], "-3");
    assert_eq!(lines[1][2].parse::<f64>().unwrap().to_bits(), (1.0_f64 / 3.0).to_bits());
    assert_eq!(lines[1][3], "tension, then shear");
    assert_eq!(lines[2][0], usize::MAX.to_string());
    assert_eq!(lines[2][1], i64::MIN.to_string());
    assert_eq!(lines[2][2].parse::<f64>().unwrap().to_bits(), (-0.0_f64).to_bits());
    assert_eq!(lines[2][3], "say \"shear\"");
    assert_eq!(lines.len(), 3);
}

#[test]
fn rows_of_the_wrong_length_are_errors() {
    let mut table = SeriesTable::new(["a", "b"]);
    let err = table.push_row(&[1.0]).unwrap_err();
    assert!(err.to_string().contains("1 values but the table has 2 columns"), "{err}");
    assert!(table.is_empty());

    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("log.csv");
    let rows = vec![vec![CsvValue::from(1_u32)], vec![CsvValue::from(1_u32), 2_u32.into()]];
    let err = write_csv(&path, &["a", "b"], rows).unwrap_err();
    assert!(matches!(&err, IoError::Length { what, expected: 2, actual: 1, .. } if what == "row 0"), "{err}");
    assert!(!path.exists());
}
