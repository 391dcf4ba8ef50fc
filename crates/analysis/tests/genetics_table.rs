//! Rod-table reader: good tables round-trip, every malformed case is a typed
//! error naming file, line and column.

use colony_analysis::table::{parse_rod_table, read_rod_table, TableError};

#[test]
fn columns_in_any_order_with_whitespace_crlf_and_comments() {
    let text = "# made by hand\r\n Length , THETA,y ,x,id,parent,allele,vx,vy,frame,diameter,extra\r\n\
                1.5, 0.25, 2, 1, 7, , 1, 0.5, -0.5, 3, 0.2, junk\r\n\
                \r\n\
                1.0, -1, 0, 0, 8, 7, 0, 0, 0, 1, 0.2, junk\r\n\
                1.2, 3, 1, 1, 9, -1, 0, 0, 0, 3, 0.2, junk\r\n";
    let f = parse_rod_table(text, "t.csv", None).unwrap();
    assert_eq!(f.len(), 2);
    assert_eq!((f[0].time, f[1].time), (1.0, 3.0));
    assert_eq!(f[0].rods.len(), 1);
    assert_eq!(f[1].rods.len(), 2);
    let r = &f[1].rods[0];
    assert_eq!((r.x, r.y, r.theta, r.length, r.vx, r.vy), (1.0, 2.0, 0.25, 1.5, 0.5, -0.5));
    assert_eq!((r.id, r.parent, r.allele), (Some(7), None, Some(1)));
    assert_eq!(f[0].rods[0].parent, Some(7));
    assert_eq!(f[1].rods[1].parent, None);
    assert!(f.iter().all(|s| s.diameter == 0.2));
}

#[test]
fn no_frame_column_gives_one_frame_and_argument_diameter() {
    let f = parse_rod_table("x,y,theta,length\n0,0,0,1\n1,1,1,1\n", "t.csv", Some(0.1)).unwrap();
    assert_eq!(f.len(), 1);
    assert_eq!((f[0].rods.len(), f[0].diameter, f[0].time), (2, 0.1, 0.0));
    assert_eq!(f[0].rods[0].id, None);
}

fn err(text: &str, d: Option<f64>) -> (TableError, String) {
    let e = parse_rod_table(text, "bad.csv", d).unwrap_err();
    let msg = e.to_string();
    assert!(msg.starts_with("bad.csv"), "{msg}");
    (e, msg)
}

#[test]
fn missing_column_names_it() {
    let (e, msg) = err("x,y,length\n0,0,1\n", Some(0.1));
    assert!(matches!(e, TableError::MissingColumn { line: 1, ref column, .. } if column == "theta"), "{msg}");
}

#[test]
fn non_numeric_value_names_line_and_column() {
    let (e, msg) = err("x,y,theta,length\n0,0,0,1\n\n0,abc,0,1\n", Some(0.1));
    assert!(matches!(e, TableError::BadValue { line: 4, ref column, .. } if column == "y"), "{msg}");
    assert!(msg.contains("line 4") && msg.contains("`y`") && msg.contains("abc"), "{msg}");
}

#[test]
fn nan_and_inf_rejected() {
    for bad in ["NaN", "inf", "-inf"] {
        let (e, msg) = err(&format!("x,y,theta,length\n0,0,{bad},1\n"), Some(0.1));
        assert!(matches!(e, TableError::NotFinite { line: 2, ref column, .. } if column == "theta"), "{msg}");
    }
}

#[test]
fn empty_tables_rejected() {
    assert!(matches!(err("", Some(0.1)).0, TableError::NoHeader { .. }));
    assert!(matches!(err("# only a comment\n\n", Some(0.1)).0, TableError::NoHeader { .. }));
    assert!(matches!(err("x,y,theta,length\n", Some(0.1)).0, TableError::NoRows { line: 1, .. }));
}

#[test]
fn diameter_rules() {
    assert!(matches!(err("x,y,theta,length\n0,0,0,1\n", None).0, TableError::NoDiameter { .. }));
    let (e, msg) = err("x,y,theta,length,diameter\n0,0,0,1,0.1\n0,0,0,1,0.2\n", None);
    assert!(matches!(e, TableError::InconsistentDiameter { line: 3, .. }), "{msg}");
    // Argument and column must agree.
    assert!(matches!(
        err("x,y,theta,length,diameter\n0,0,0,1,0.1\n", Some(0.2)).0,
        TableError::InconsistentDiameter { line: 2, .. }
    ));
    assert!(parse_rod_table("x,y,theta,length,diameter\n0,0,0,1,0.1\n", "t", Some(0.1)).is_ok());
    assert!(matches!(err("x,y,theta,length,diameter\n0,0,0,1,0\n", None).0, TableError::OutOfRange { line: 2, .. }));
    assert!(matches!(err("x,y,theta,length\n0,0,0,1\n", Some(-1.0)).0, TableError::OutOfRange { .. }));
}

#[test]
fn other_malformed_rows() {
    assert!(matches!(
        err("x,y,theta,length\n0,0,0\n", Some(0.1)).0,
        TableError::FieldCount { line: 2, expected: 4, found: 3, .. }
    ));
    assert!(matches!(err("x,y,theta,length\n0,0,0,-1\n", Some(0.1)).0, TableError::OutOfRange { line: 2, .. }));
    assert!(matches!(err("x,y,x,theta,length\n0,0,0,0,1\n", Some(0.1)).0, TableError::DuplicateColumn { line: 1, .. }));
    let (e, msg) = err("x,y,theta,length,id\n0,0,0,1,1.5\n", Some(0.1));
    assert!(matches!(e, TableError::BadValue { line: 2, ref column, .. } if column == "id"), "{msg}");
    assert!(matches!(err("x,y,theta,length,allele\n0,0,0,1,-2\n", Some(0.1)).0, TableError::BadValue { .. }));
}

#[test]
fn reads_files_and_reports_missing_ones() {
    let dir = std::env::temp_dir().join(format!("genetics_table_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join("rods.csv");
    std::fs::write(&p, "x,y,theta,length\n0,0,0,1\n").unwrap();
    assert_eq!(read_rod_table(&p, Some(0.1)).unwrap()[0].rods.len(), 1);
    let missing = dir.join("nope.csv");
    let e = read_rod_table(&missing, Some(0.1)).unwrap_err();
    assert!(matches!(e, TableError::Io { .. }) && e.to_string().contains("nope.csv"));
    std::fs::remove_dir_all(&dir).unwrap();
}
