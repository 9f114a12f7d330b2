"""Python-side tests (unittest). Run from the repository root:
    /usr/bin/python3 -m unittest discover -s tests/python -t .
"""
