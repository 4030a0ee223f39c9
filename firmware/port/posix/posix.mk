# firmware/port/posix: (being written)
