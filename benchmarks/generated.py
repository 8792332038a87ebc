"""The generated blocks of the pages: every number in README.md and docs/ comes from a command, and the
research record's pages (experiments/) quote their current tables the same way.

    python -m benchmarks.generated           # fill every block with what its command prints now
    python -m benchmarks.generated --check   # exit 1, naming the blocks, when one differs

A block is the lines between ``<!-- generated: python -m MODULE ARGS -->`` and ``<!-- /generated -->``;
its command runs from the repository's root as ``python -m`` would run it (``runpy``, in this process, so
that what a module caches is computed once), so a block may quote the research record (``python -m
experiments.targets``) without this package importing it.
"""

import argparse
import contextlib
import io
import os
import re
import runpy
import shlex
import sys
from pathlib import Path

from benchmarks.atomic import write_text

ROOT = Path(__file__).resolve().parent.parent
BLOCK = re.compile(r"(<!-- generated: python -m (\S+)(.*?) -->\n)(.*?)(<!-- /generated -->)", flags=re.S)


def pages(root: Path = ROOT) -> list[Path]:
    """The pages with generated blocks: README.md, the docs and the research record's pages."""
    return [root / "README.md", *sorted((root / "docs").glob("*.md")), *sorted((root / "experiments").glob("*.md"))]


def output(module: str, arguments: str, root: Path = ROOT) -> str:
    """What ``python -m module arguments`` prints, run from ``root``."""
    printed = io.StringIO()
    argv, cwd = sys.argv, os.getcwd()
    sys.argv = [module, *shlex.split(arguments)]
    imported = sys.modules.pop(module, None)  # run as a script, beside the module a test may hold imported
    try:
        os.chdir(root)
        with contextlib.redirect_stdout(printed):
            runpy.run_module(module, run_name="__main__", alter_sys=False)
    except SystemExit as error:
        if error.code not in (None, 0):
            raise RuntimeError(f"python -m {module}{arguments} exited with {error.code}") from error
    finally:
        sys.argv = argv
        os.chdir(cwd)
        if imported is not None:
            sys.modules[module] = imported
    text = printed.getvalue()
    return text if text.endswith("\n") else text + "\n"


def blocks(text: str) -> list[tuple[str, str, str]]:
    """Each block of a page: its module, its arguments and the text it holds now."""
    return [(match[2], match[3], match[4]) for match in BLOCK.finditer(text)]


def fill(text: str, root: Path = ROOT) -> str:
    """The page with every block holding what its command prints now."""
    return BLOCK.sub(lambda match: match[1] + output(match[2], match[3], root) + match[5], text)


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--check", action="store_true", help="change nothing; exit 1 when a block is stale")
    args = parser.parse_args(argv)
    stale = []
    for page in pages():
        text = page.read_text()
        filled = fill(text)
        if filled != text:
            stale.append(page.relative_to(ROOT).as_posix())
            if not args.check:
                write_text(page, filled)
    if args.check and stale:
        print(f"stale generated blocks in: {', '.join(stale)} (python -m benchmarks.generated fills them)")
        raise SystemExit(1)
    print("every generated block is what its command prints" if args.check else f"filled: {', '.join(stale) or 'none'}")


if __name__ == "__main__":
    main()
