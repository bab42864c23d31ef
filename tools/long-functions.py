#!/usr/bin/env python3
"""Lists the functions of the module's C++ sources whose bodies run over LIMIT lines (default 80).

    python3 tools/long-functions.py [LIMIT] [FOLDER ...]   (default folders: src include)

A heuristic for code in the repo's .clang-format (ITK's) style: a function body is a line holding
only `{` after a line that ends a signature (`)`, `const`, `override`, ...), up to the `}` at the
same indentation. Counts are body lines, braces included. Lambdas and class bodies are not counted.
"""
import glob
import re
import sys

SIGNATURE_END = re.compile(r"(\)|\bconst|\boverride|\bfinal|\bnoexcept|->\s*[\w:<>, ]+)\s*$")
CONTROL = re.compile(r"^(if|for|while|switch|else|catch|do|try)\b")


def long_functions(path, limit):
    lines = open(path, encoding="utf-8").read().split("\n")
    found = []
    i = 1
    while i < len(lines):
        opening = re.match(r"^(\s*)\{\s*$", lines[i])
        previous = lines[i - 1].strip()
        if opening and SIGNATURE_END.search(previous) and not CONTROL.match(previous):
            indent = opening.group(1)
            end = i + 1
            while end < len(lines) and not re.match("^" + indent + r"\}", lines[end]):
                end += 1
            start = i - 1
            while start > 0 and lines[start - 1].strip() and not re.search(r"[;}/]\s*$", lines[start - 1]):
                start -= 1
            if end - i + 1 > limit:
                name = " ".join(line.strip() for line in lines[start:i])
                found.append((end - i + 1, "%s:%d" % (path, i + 1), name[:100]))
            if not indent:
                i = end
        i += 1
    return found


def main():
    args = sys.argv[1:]
    limit = int(args.pop(0)) if args and args[0].isdigit() else 80
    folders = args or ["src", "include"]
    found = []
    for folder in folders:
        for pattern in ("*.h", "*.hxx", "*.cxx"):
            for path in sorted(glob.glob(folder + "/" + pattern)):
                found += long_functions(path, limit)
    for lines, where, name in sorted(found, reverse=True):
        print(lines, where, name)
    print("%d function(s) over %d lines" % (len(found), limit))


if __name__ == "__main__":
    main()
