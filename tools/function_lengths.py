#!/usr/bin/env python3
"""Lists the longest functions in src/ and include/ (C++), longest first.

Usage: python3 tools/function_lengths.py [--top N] [paths...]

A function is a brace block whose header (the text since the previous ';',
'{' or '}') has a parameter list and is not a control statement, a lambda
or a type. Its length counts the lines from the header's first line to the
closing brace. Lambdas and local blocks count towards the function that
holds them. A heuristic, not a parser: good enough to find long functions.
"""
import argparse
import pathlib
import re

CONTROL = re.compile(r"^\s*(if|for|while|switch|catch|do|else|try)\b")
TYPE = re.compile(r"\b(struct|class|union|enum|namespace)\b[^()]*$")
NAME = re.compile(r"((?:[~\w]+(?:<[^<>()]*>)?::)*[~\w]+)\s*\([^()]*(?:\([^()]*\)[^()]*)*\)\s*(?:const|override|final|noexcept|mutable|->[^{]*|:[^{]*|\s)*$",
                  re.S)


def strip(text):
    """Blanks comments, strings and character literals, keeping newlines."""
    out, i, n = [], 0, len(text)
    while i < n:
        c = text[i]
        if text.startswith("//", i):
            j = text.find("\n", i)
            j = n if j < 0 else j
            out.append(" " * (j - i))
            i = j
        elif text.startswith("/*", i):
            j = text.find("*/", i + 2)
            j = n if j < 0 else j + 2
            out.append("".join(ch if ch == "\n" else " " for ch in text[i:j]))
            i = j
        elif text.startswith('R"', i):
            m = re.match(r'R"([^(]*)\(', text[i:])
            end = text.find(")" + m.group(1) + '"', i) if m else -1
            j = n if end < 0 else end + len(m.group(1)) + 2
            out.append("".join(ch if ch == "\n" else " " for ch in text[i:j]))
            i = j
        elif c in "\"'":
            j = i + 1
            while j < n and text[j] != c:
                j += 2 if text[j] == "\\" else 1
            out.append(c + " " * (min(j, n) - i - 1) + c)
            i = j + 1
        else:
            out.append(c)
            i += 1
    return "".join(out)


def functions(path):
    text = strip(path.read_text(errors="replace"))
    stack = []  # (is_function, name, start line) per open brace
    header_start = 0
    found = []
    line = 1
    for i, c in enumerate(text):
        if c == "\n":
            line += 1
        elif c in ";{}":
            if c == "{":
                header = text[header_start:i]
                inside = any(f for f, _, _ in stack)
                m = NAME.search(header.strip()) if header.strip() else None
                is_function = (not inside and m is not None and not CONTROL.match(header)
                               and not TYPE.search(header) and "=" not in header.split("(")[0]
                               and not header.rstrip().endswith("]"))
                start = line - text[header_start + len(header) - len(header.lstrip()):i].count("\n")
                stack.append((is_function, m.group(1) if is_function else "", start))
            elif c == "}" and stack:
                is_function, name, start = stack.pop()
                if is_function:
                    found.append((line - start + 1, name, str(path), start))
            header_start = i + 1
    return found


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--top", type=int, default=10)
    parser.add_argument("paths", nargs="*", default=["src", "include"])
    args = parser.parse_args()
    root = pathlib.Path(__file__).resolve().parent.parent
    files = []
    for name in args.paths:
        base = pathlib.Path(name) if pathlib.Path(name).is_absolute() else root / name
        files += [base] if base.is_file() else sorted(p for p in base.rglob("*") if p.suffix in {".cpp", ".hpp", ".in"})
    found = []
    for path in files:
        found += functions(path)
    found.sort(key=lambda item: -item[0])
    for length, name, path, start in found[: args.top]:
        print(f"{length:5d}  {name}  {pathlib.Path(path).relative_to(root)}:{start}")


if __name__ == "__main__":
    main()
