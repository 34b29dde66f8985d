(iflz time 1)
