#--set faults[0].kind: ste[033333333333333333333333].kind: stepı20.kind: stepı[0].sprul.nanes[ep=20
fi2}}
2]}}
