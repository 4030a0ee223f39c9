# firmware/canopen: (being written)
