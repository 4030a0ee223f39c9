"""Shared by the CLI tests that record a live LCM run: whether lo has LCM's multicast route."""


def lo_has_route():
    """True when /proc/net/route has 224.0.0.0/4 on lo (LCM's default multicast needs it)."""
    with open("/proc/net/route") as f:
        for line in f.readlines()[1:]:
            c = line.split()
            if c[0] == "lo" and int(c[1], 16) == 0xE0 and int(c[7], 16) == 0xF0:  # 224.0.0.0/4, little-endian hex
                return True
    return False
