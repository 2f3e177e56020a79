"""Fail if a LaTeX log reports undefined citations/references or missing figures."""
import re
import sys

BAD = [
    re.compile(r"Citation `[^']*' .*undefined"),
    re.compile(r"Reference `[^']*' .*undefined"),
    re.compile(r"There were undefined (references|citations)"),
    re.compile(r"File `[^']*' not found"),
]


def main(paths):
    failed = False
    for path in paths:
        text = open(path, errors="replace").read()
        for pattern in BAD:
            for m in pattern.finditer(text):
                print(f"{path}: {m.group(0)}", file=sys.stderr)
                failed = True
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
