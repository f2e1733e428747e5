# sources of sim/io (target_sources on polygran_sim)
