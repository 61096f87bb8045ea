"""The command line: thin over the library. ``main(argv) -> int``; no traceback reaches the user."""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence
from pathlib import Path

from studytool import __version__
from studytool.errors import StudytoolError


def _cmd_verify(args: argparse.Namespace) -> int:
    from studytool import verify

    checks = []
    for title, group in verify.GROUPS:
        print(f"# {title}")
        for check in group():
            checks.append(check)
            if args.all or not check.passed or check.note:
                print(check.line())
    failed = [c for c in checks if not c.passed]
    print(f"{len(checks) - len(failed)} passed, {len(failed)} failed")
    if args.markdown:
        verify.write_markdown(Path(args.markdown), checks)
        print(f"wrote {args.markdown}")
    return 1 if failed else 0


def _cmd_new(args: argparse.Namespace) -> int:
    from studytool.study.template import write_template

    path = write_template(Path(args.workbook), bridge=args.bridge, overwrite=args.force)
    print(f"wrote {path}: fill in the yellow cells, then run  studytool validate {path}")
    return 0


def _cmd_validate(args: argparse.Namespace) -> int:
    from studytool.errors import StudySheetError
    from studytool.study.sheet import load_study

    try:
        spec, cases = load_study(args.workbook)
    except StudySheetError as exc:
        n = len(exc.problems)
        print(f"{args.workbook}: {n} problem{'s' if n != 1 else ''}", file=sys.stderr)
        for line in exc.problems:
            print(f"  {line}", file=sys.stderr)
        return 1
    grid = ", ".join(f"{name} ({len(values)})" for name, values in spec.grid) or "none"
    print(f"{args.workbook}: valid — study '{spec.name}', {spec.case_count} case{'s' if spec.case_count != 1 else ''}")
    print(f"  grid ({spec.grid_rule}): {grid}; explicit cases: {spec.explicit_cases}")
    print(f"  effects: {', '.join(spec.effects)}; histories kept: {spec.keep_histories}")
    return 0


def _cmd_demo(args: argparse.Namespace) -> int:
    from studytool.examples import seed_reference_case

    print(seed_reference_case())
    return 0


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="studytool",
        description="Parametric impact studies of bridges crossed by moving vehicles.",
    )
    parser.add_argument("--version", action="version", version=f"studytool {__version__}")
    parser.add_argument("--debug", action="store_true", help="show the traceback of an internal error")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    p = sub.add_parser("verify", help="check the solver against the seed's published tables")
    p.add_argument("--all", action="store_true", help="print every check, not only failures and noted ones")
    p.add_argument("--markdown", metavar="FILE", help="also write the checks as a Markdown report")
    p.set_defaults(func=_cmd_verify)
    p = sub.add_parser("new", help="write a blank, documented study workbook")
    p.add_argument("workbook", metavar="STUDY.xlsx")
    p.add_argument("--bridge", default="beam", help="bridge model of the study (beam)")
    p.add_argument("--force", action="store_true", help="overwrite an existing file")
    p.set_defaults(func=_cmd_new)
    p = sub.add_parser("validate", help="check a study workbook and list every problem")
    p.add_argument("workbook", metavar="STUDY.xlsx")
    p.set_defaults(func=_cmd_validate)
    p = sub.add_parser("demo", help="run the seed's reference case and print its amplification factors")
    p.set_defaults(func=_cmd_demo)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    if not getattr(args, "func", None):
        parser.print_help()
        return 2
    try:
        return int(args.func(args))
    except StudytoolError as exc:
        print(f"studytool: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("studytool: interrupted", file=sys.stderr)
        return 130
    except Exception as exc:  # noqa: BLE001 - no traceback reaches the user unless asked for
        if args.debug:
            raise
        print(f"studytool: internal error ({type(exc).__name__}: {exc}); rerun with --debug for the traceback", file=sys.stderr)
        return 3


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
