mod rrd;
