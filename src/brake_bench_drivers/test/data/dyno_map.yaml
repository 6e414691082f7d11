# CAN signal map of the test dyno (dyno.dbc): other names, units and layout than the bench's own DBC.
format: brake_bench can map 1
dbc: dyno.dbc
inputs:
  pressure: {message: BrkSys_Status, signal: BrkLinePrs}
  temperature: {message: BrkSys_Status, signal: RotorTemp, timeout_s: 0.5}
  stop_number: {message: BrkSys_Status, signal: StopNr}
  speed: {message: Dyno_Speed, signal: RollSpd}
setpoints:
  pressure: {message: Dyno_Cmd, signal: BrkPrsReq}
  speed: {message: Dyno_Cmd, signal: SpdReq}
messages:
  BrkSys_Status: {counter: AliveCtr, crc: Chks}
  Dyno_Speed: {counter: SpdCtr}
  Dyno_Cmd: {counter: CmdCtr, crc: CmdChks}
