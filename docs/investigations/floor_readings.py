"""The tension floor's readings through chapter 5's fixed list of claims (powerstroke.validation.floor):
prints the table of docs/thesis-decoding.md section 12, or writes it between its markers with --write.

    python docs/investigations/floor_readings.py [--write]

About 10 s after the engines are compiled. tests/test_floor_readings.py holds the record to this output.
"""

import sys
from pathlib import Path

from powerstroke.validation import floor

RECORD = Path(__file__).resolve().parents[1] / "thesis-decoding.md"
START, END = "<!-- floor-readings table: docs/investigations/floor_readings.py -->", "<!-- end of the table -->"


def main() -> None:
    table = floor.markdown(floor.table())
    if "--write" not in sys.argv[1:]:
        print(table)
        return
    text = RECORD.read_text()
    head, rest = text.split(START)
    _, tail = rest.split(END)
    RECORD.write_text(f"{head}{START}\n{table}\n{END}{tail}")
    print(f"wrote the table into {RECORD}")


if __name__ == "__main__":
    main()
