# a config with only comments

   # nothing else
