#!/usr/bin/python3
"""Lists the C/C++ functions longer than a limit (default 80 lines), from the signature to the closing brace.

Usage: scripts/function_lengths.py [--max N] [--check] PATH...  (folders are searched for .c .h .cpp .hpp)
A function is a brace block at namespace or class scope whose header (the text since the previous ';', '{' or '}')
holds a parameter list: free and member functions, constructors, TEST bodies, lambdas at namespace scope. Lambdas and
local classes inside a function count as part of it. Comments, strings, character literals and preprocessor lines are blanked first, so
braces inside them do not count. With --check the exit status is 1 when any function is too long (ctest
`function_lengths`).
"""
from __future__ import annotations

import argparse
import pathlib
import re
import sys

_SCOPES = re.compile(r"^\s*(template\s*<.*>\s*)?(class|struct|union|namespace|enum)\b", re.S)
_NAME = re.compile(r"([~\w:<>]+)\s*\(")


def _blank(text: str) -> str:
    """The text with comments, strings, character literals and preprocessor lines replaced by spaces (newlines kept)."""
    text = re.sub(r"^[ \t]*#(?:[^\n]*\\\n)*[^\n]*", lambda m: re.sub(r"[^\n]", " ", m.group(0)), text, flags=re.M)
    out, i, n = [], 0, len(text)
    while i < n:
        c = text[i]
        if text.startswith("//", i):
            j = text.find("\n", i)
            j = n if j < 0 else j
        elif text.startswith("/*", i):
            j = text.find("*/", i + 2)
            j = n if j < 0 else j + 2
        elif c == 'R' and text.startswith('R"', i) and (i == 0 or not (text[i - 1].isalnum() or text[i - 1] == "_")):
            d = text.find("(", i + 2)
            end = ")" + text[i + 2:d] + '"'
            j = text.find(end, d)
            j = n if j < 0 else j + len(end)
        elif c in "\"'":
            if c == "'" and i > 0 and text[i - 1].isalnum():  # a digit separator: 1'000
                out.append(" ")
                i += 1
                continue
            j = i + 1
            while j < n and text[j] != c:
                j += 2 if text[j] == "\\" else 1
            j += 1
        else:
            out.append(c)
            i += 1
            continue
        out.append("".join(ch if ch == "\n" else " " for ch in text[i:j]))
        i = j
    return "".join(out)


def functions(text: str) -> list[tuple[str, int, int]]:
    """(name, first line, last line) of every function at namespace or class scope in the source text."""
    code = _blank(text)
    found = []
    stack: list[bool] = []  # per open brace: is it a function body (or inside one)?
    header_start = 0
    for i, c in enumerate(code):
        if c not in "{};":
            continue
        if c == ";":
            header_start = i + 1
            continue
        if c == "{":
            inside = bool(stack) and stack[-1]
            header = code[header_start:i]
            is_function = not inside and "(" in header and not _SCOPES.match(header) and header.rstrip()[-1:] != "="
            if is_function:
                head = header.lstrip()
                first = code.count("\n", 0, header_start + (len(header) - len(head))) + 1
                names = _NAME.findall(header)
                found.append([names[0] if names else "?", first, i])
            stack.append(inside or is_function)
        else:  # "}"
            was_function = stack.pop() if stack else False
            if was_function and not (stack and stack[-1]):
                f = found[-1]
                if isinstance(f[2], int) and len(f) == 3:
                    f[2] = code.count("\n", 0, i) + 1
                    f.append(True)
        header_start = i + 1
    return [(f[0], f[1], f[2]) for f in found if len(f) == 4]


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--max", type=int, default=80)
    parser.add_argument("--check", action="store_true")
    parser.add_argument("paths", nargs="+")
    args = parser.parse_args()
    files = []
    for p in map(pathlib.Path, args.paths):
        files += sorted(q for q in p.rglob("*") if q.suffix in (".c", ".h", ".cpp", ".hpp")) if p.is_dir() else [p]
    long = []
    for f in files:
        for name, first, last in functions(f.read_text(encoding="utf-8", errors="replace")):
            if last - first + 1 > args.max:
                long.append((last - first + 1, f"{f}:{first}", name))
    for lines, where, name in sorted(long, reverse=True):
        print(f"{lines:5d}  {where}  {name}")
    if args.check:
        print(f"function_lengths: {len(long)} over {args.max} lines" if long else "function_lengths: ok")
        return 1 if long else 0
    return 0


if __name__ == "__main__":
    sys.exit(main())
