# The behaviour recognised for one person.
std_msgs/Header header  # stamp: of the newest frame the decision rests on; frame_id: as the skeletons'
uint32 person_id
string label            # class name, or none when the decision is rejected (score or margin too low)
int32 class_index       # index into the model's classes, -1 for none
float64 score           # score of the best class (also when rejected)
float64 margin          # best minus second-best score
float64[] scores        # score of every class, in the model's class order (see RecognizerStatistics)
uint32 frames           # number of frames the decision rests on
