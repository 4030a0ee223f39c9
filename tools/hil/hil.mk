# tools/hil: (being written)
