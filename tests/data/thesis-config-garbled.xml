<?xml version="1.0" encoding="UTF-8" ?>
<GENETIC-CONFIG-FILE>
 <GeneticVariables>
 <Generations>
                     5
                          </Generations><!-- The Number of Generations to Run for -->
                        10 </PopulationSize><!-- The Size of each Population -->
 <PopulationSize>
                     200 </MaxNodeGrowth><!-- The Maximum Nodes a Genome can grow for -->
 <MaxNodeGrowth>
 <GrowthLimitType>
                    SIZE </GrowthLimitType> <!-- The Limit used for growth: DEPTH or SIZE-->
                             </TournamentSize><!-- The Number of Genomes selected for a Tournament -->
 <TournamentSize>
                      2
 <CrossOverRate>
                         0.9 </CrossOverRate><!-- The CrossoverRate during Re-Population -->
 <MutationRate>
                       0.1
                             </MutationRate><!-- The MutationRate during Re-Population -->
 </GeneticVariables>
   <GeneticOperators>
               <BinaryOperators>
                                                              </BinaryOperator>
                       <BinaryOperator>
                       <BinaryOperator>
                                                              </BinaryOperator>
                                                      *
                                                               </BinaryOperator>
                       <BinaryOperator>
                       <BinaryOperator>
                                                      1
                                                               </BinaryOperator>
               </BinaryOperators>
               <UnaryOperators>
                       <UnaryOperator>
                                              ABS
                                                       </UnaryOperator>
               </UnaryOperators>
               <TernaryOperators>
                       <TernaryOperator> IFLZ </TernaryOperator>
               </TernaryOperators>
       </GeneticOperators>
       <Physics>
               <Gravity>
                               -9.81
                                       </Gravity><!-- Default Gravity recommended by ODE -->
       </Physics>
       <Other>
                               2500
               <MaxSimSteps>
                                       </MaxSimSteps>
       </Other>
       </GENETIC-CONFIG-FILE>
