mod rrd;
mod rrd_sleigh;
mod sleigh;
