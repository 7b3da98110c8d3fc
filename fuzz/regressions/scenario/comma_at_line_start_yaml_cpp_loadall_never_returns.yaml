#controller tgelqr0
#set controter=[0, 0nter=[0, 0
,] #-2set sensor.poes/mambo.yaml
controller: ../conontrid.yaml
reference: {type: lemniscate, center: [0, 0, -1], amplitude: 1.5, freudeGGGGGGGGGGGGGGGGGGGGGGGGGGGGGGGGGG: [5, -5, 10]}
metrics: {start: 0.5, enet r}
