string task
string worker
# s, cell time
float64 start
float64 end
