# sources of sim/analysis (target_sources on polygran_sim)
