# host/flash: the Intel HEX reader, the board table, avrdude's output read from recorded
# transcripts (real 7.1 runs against the HIL board; 8.x from its message formats), and the
# avrdude runner's time limits against stand-in programs.
gaitlab_add_suite(flash LIBS gaitlab_flash)
