"""What the fuzz loops (fuzz_missions.py, fuzz_files.py) count as a defect
in one finished run of uavplan: a signal, an exit code other than 0, 2 and
3, an error that is not one line starting "uavplan: ", or a raw ESC on
stderr (data that could drive the terminal). None when the run is fine."""


def defect(returncode, stderr):
    if returncode < 0:
        return f"signal {-returncode}"
    if returncode not in (0, 2, 3):
        return f"exit {returncode}"
    if returncode == 2 and (len(stderr.strip().split("\n")) != 1 or not stderr.startswith("uavplan: ")):
        return "unclear error (not one line)"
    if "\x1b" in stderr:
        return "a raw ESC on stderr"
    return None
