param set-default CA_ROTOR_COUNT 1
param set-default CA_ROTOR0_AZ 0
param set-default CA_ROTOR0_ZZ 0
