//! Exit codes and messages that every command keeps (CONTRACT.md).

use crate::util;

#[test]
fn usage_errors_exit_2() {
    let o = util::run(&["grid", "--cell", "10"]);
    assert_eq!(o.status.code(), Some(2), "{}", util::stderr(&o));
    let o = util::run(&["no-such-command"]);
    assert_eq!(o.status.code(), Some(2));
}

#[test]
fn help_lists_every_contract_command() {
    let o = util::run(&["--help"]);
    assert_eq!(o.status.code(), Some(0));
    let text = util::stdout(&o);
    for cmd in [
        "run",
        "grid",
        "sample",
        "waves",
        "refract",
        "profile",
        "sph",
        "surface",
        "fit-barrel",
        "resect",
        "project",
        "rectify",
    ] {
        assert!(text.contains(cmd), "--help lacks {cmd}: {text}");
    }
}
