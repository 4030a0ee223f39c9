# firmware/link: (being written)
